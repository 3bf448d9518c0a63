#include "rasterization.hpp"

#include <algorithm>
#include <cmath>

namespace agdds::splat::detail {

namespace {

constexpr int kTilePixels = kTileSize * kTileSize;

/// The pixel rectangle of a tile, clipped to the image.
struct TileRect {
  int x0, y0, x1, y1;
};

TileRect tile_rect(int tile, const TileBins& bins, int width, int height) {
  const int tx = tile % bins.tiles_x, ty = tile / bins.tiles_x;
  return {tx * kTileSize, ty * kTileSize, std::min((tx + 1) * kTileSize, width), std::min((ty + 1) * kTileSize, height)};
}

/// Alpha of splat s at offset (dx, dy) from its centre, shared by every kernel so all passes make
/// the same skip decisions. Returns false where the splat does not contribute (alpha < 1/255).
/// `gauss` is exp(-sigma); `clamped` is true where alpha was capped at 0.99 (zero derivative).
template <typename Scalar>
inline bool splat_alpha(const ProjectedSplat<Scalar>& s, Scalar dx, Scalar dy, Scalar& alpha, Scalar& gauss,
                        bool& clamped) {
  const Scalar sigma = Scalar(0.5) * (s.conic_a * dx * dx + s.conic_c * dy * dy) + s.conic_b * dx * dy;
  if (sigma > s.max_sigma) return false;  // cheap reject before the exp
  gauss = std::exp(-sigma);
  const Scalar a = s.opacity * gauss;
  if (a < Scalar(kMinAlpha)) return false;
  clamped = a > Scalar(kMaxAlpha);
  alpha = clamped ? Scalar(kMaxAlpha) : a;
  return true;
}

/// Index of tile (tx, ty) within the tile box of a splat: its slot is slot_offset + this.
template <typename Scalar>
inline int slot_of(const ProjectedSplat<Scalar>& s, int tile, const TileBins& bins) {
  const int tx = tile % bins.tiles_x, ty = tile / bins.tiles_x;
  return s.slot_offset + (ty - s.ty0) * (s.tx1 - s.tx0) + (tx - s.tx0);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Forward
// ---------------------------------------------------------------------------------------------

template <typename Scalar>
long long rasterize_tile_forward(int tile, const std::vector<ProjectedSplat<Scalar>>& splats, const TileBins& bins,
                            RenderImagesT<Scalar>& out, PixelState<Scalar>& state) {
  const int width = out.width;
  const TileRect r = tile_rect(tile, bins, width, out.height);
  const int tw = r.x1 - r.x0, th = r.y1 - r.y0;

  Scalar T[kTilePixels], acc_r[kTilePixels], acc_g[kTilePixels], acc_b[kTilePixels], acc_z[kTilePixels],
      acc_w[kTilePixels], acc_t[kTilePixels];
  int last[kTilePixels];
  bool done[kTilePixels];
  for (int p = 0; p < kTilePixels; ++p) {
    T[p] = 1;
    acc_r[p] = acc_g[p] = acc_b[p] = acc_z[p] = acc_w[p] = acc_t[p] = 0;
    last[p] = -1;
    done[p] = false;
  }
  int active = tw * th;
  long long blends = 0;

  const int begin = bins.tile_offsets[tile], end = bins.tile_offsets[tile + 1];
  for (int e = begin; e < end && active > 0; ++e) {
    const ProjectedSplat<Scalar>& s = splats[bins.entries[e]];
    const int x0 = std::max(s.x0, r.x0), x1 = std::min(s.x1, r.x1);
    const int y0 = std::max(s.y0, r.y0), y1 = std::min(s.y1, r.y1);
    for (int y = y0; y < y1; ++y) {
      const Scalar dy = Scalar(y) + Scalar(0.5) - s.mean_y;
      int p = (y - r.y0) * kTileSize + (x0 - r.x0);
      for (int x = x0; x < x1; ++x, ++p) {
        if (done[p]) continue;
        const Scalar dx = Scalar(x) + Scalar(0.5) - s.mean_x;
        Scalar alpha, gauss;
        bool clamped;
        if (!splat_alpha(s, dx, dy, alpha, gauss, clamped)) continue;
        const Scalar w = alpha * T[p];
        ++blends;
        acc_r[p] += w * s.rgb[0];
        acc_g[p] += w * s.rgb[1];
        acc_b[p] += w * s.rgb[2];
        acc_z[p] += w * s.depth_m;
        acc_w[p] += w;
        acc_t[p] += w * s.target;
        T[p] *= Scalar(1) - alpha;
        last[p] = e;
        if (T[p] < Scalar(kMinTransmittance)) {
          done[p] = true;
          --active;
        }
      }
    }
  }

  for (int ly = 0; ly < th; ++ly)
    for (int lx = 0; lx < tw; ++lx) {
      const int p = ly * kTileSize + lx;
      const int q = (r.y0 + ly) * width + (r.x0 + lx);
      out.rgb[3 * q + 0] = acc_r[p];
      out.rgb[3 * q + 1] = acc_g[p];
      out.rgb[3 * q + 2] = acc_b[p];
      out.depth_m[q] = acc_w[p] > Scalar(0) ? acc_z[p] / acc_w[p] : Scalar(0);
      out.alpha[q] = acc_w[p];
      out.target[q] = acc_t[p];
      state.final_transmittance[q] = T[p];
      state.last_entry[q] = last[p];
      state.alpha[q] = out.alpha[q];
      state.depth_m[q] = out.depth_m[q];
    }
  return blends;
}

// ---------------------------------------------------------------------------------------------
// Backward
// ---------------------------------------------------------------------------------------------

template <typename Scalar>
void rasterize_tile_backward(int tile, const std::vector<ProjectedSplat<Scalar>>& splats, const TileBins& bins,
                             const PixelState<Scalar>& state, const RenderImagesT<Scalar>& grad,
                             std::vector<SplatGradient<Scalar>>& slots) {
  const int width = grad.width;
  const TileRect r = tile_rect(tile, bins, width, grad.height);
  const int tw = r.x1 - r.x0, th = r.y1 - r.y0;

  // Per pixel: transmittance walked back to front, the sum behind the current splat of
  // w_j * (dL/dpixel . channels_j), and dL/d(channel) for the six composited channels
  // (r, g, b, z, 1, target). Expected depth D = Z / W with Z = sum z w and W = sum w = alpha, so
  // dL/dZ = g_D / W and dL/dW = g_A - g_D D / W.
  Scalar T[kTilePixels], S[kTilePixels], g_r[kTilePixels], g_g[kTilePixels], g_b[kTilePixels], g_z[kTilePixels],
      g_one[kTilePixels], g_t[kTilePixels];
  int last[kTilePixels];
  int max_last = -1;
  for (int p = 0; p < kTilePixels; ++p) last[p] = -1;
  for (int ly = 0; ly < th; ++ly)
    for (int lx = 0; lx < tw; ++lx) {
      const int p = ly * kTileSize + lx;
      const int q = (r.y0 + ly) * width + (r.x0 + lx);
      T[p] = state.final_transmittance[q];
      S[p] = 0;
      last[p] = state.last_entry[q];
      max_last = std::max(max_last, last[p]);
      g_r[p] = grad.rgb.empty() ? Scalar(0) : grad.rgb[3 * q + 0];
      g_g[p] = grad.rgb.empty() ? Scalar(0) : grad.rgb[3 * q + 1];
      g_b[p] = grad.rgb.empty() ? Scalar(0) : grad.rgb[3 * q + 2];
      g_t[p] = grad.target.empty() ? Scalar(0) : grad.target[q];
      const Scalar gA = grad.alpha.empty() ? Scalar(0) : grad.alpha[q];
      const Scalar gD = grad.depth_m.empty() ? Scalar(0) : grad.depth_m[q];
      const Scalar W = state.alpha[q];
      if (W > Scalar(0)) {
        g_z[p] = gD / W;
        g_one[p] = gA - gD * state.depth_m[q] / W;
      } else {
        g_z[p] = 0;
        g_one[p] = gA;
      }
    }

  const int begin = bins.tile_offsets[tile], end = bins.tile_offsets[tile + 1];
  for (int e = end - 1; e >= begin; --e) {
    const ProjectedSplat<Scalar>& s = splats[bins.entries[e]];
    SplatGradient<Scalar>& out = slots[slot_of(s, tile, bins)];
    out.set_zero();
    if (e > max_last) continue;
    const int x0 = std::max(s.x0, r.x0), x1 = std::min(s.x1, r.x1);
    const int y0 = std::max(s.y0, r.y0), y1 = std::min(s.y1, r.y1);
    Scalar s_mx = 0, s_my = 0, s_a = 0, s_b = 0, s_c = 0, s_o = 0, s_r = 0, s_g = 0, s_bl = 0, s_z = 0, s_t = 0;
    for (int y = y0; y < y1; ++y) {
      const Scalar dy = Scalar(y) + Scalar(0.5) - s.mean_y;
      int p = (y - r.y0) * kTileSize + (x0 - r.x0);
      for (int x = x0; x < x1; ++x, ++p) {
        if (e > last[p]) continue;
        const Scalar dx = Scalar(x) + Scalar(0.5) - s.mean_x;
        Scalar alpha, gauss;
        bool clamped;
        if (!splat_alpha(s, dx, dy, alpha, gauss, clamped)) continue;
        const Scalar ra = Scalar(1) / (Scalar(1) - alpha);
        const Scalar Ti = T[p] * ra;
        const Scalar w = alpha * Ti;
        s_r += w * g_r[p];
        s_g += w * g_g[p];
        s_bl += w * g_b[p];
        s_z += w * g_z[p];
        s_t += w * g_t[p];
        const Scalar cg = s.rgb[0] * g_r[p] + s.rgb[1] * g_g[p] + s.rgb[2] * g_b[p] + s.depth_m * g_z[p] + g_one[p] +
                          s.target * g_t[p];
        const Scalar dL_dalpha = Ti * cg - S[p] * ra;
        S[p] += w * cg;
        T[p] = Ti;
        if (clamped) continue;
        s_o += gauss * dL_dalpha;
        const Scalar dL_dsigma = -alpha * dL_dalpha;
        s_a += Scalar(0.5) * dx * dx * dL_dsigma;
        s_b += dx * dy * dL_dsigma;
        s_c += Scalar(0.5) * dy * dy * dL_dsigma;
        // sigma depends on the mean through d = pixel - mean.
        s_mx -= (s.conic_a * dx + s.conic_b * dy) * dL_dsigma;
        s_my -= (s.conic_b * dx + s.conic_c * dy) * dL_dsigma;
      }
    }
    out.mean_x = s_mx;
    out.mean_y = s_my;
    out.conic_a = s_a;
    out.conic_b = s_b;
    out.conic_c = s_c;
    out.opacity = s_o;
    out.rgb[0] = s_r;
    out.rgb[1] = s_g;
    out.rgb[2] = s_bl;
    out.depth_m = s_z;
    out.target = s_t;
  }
}

// ---------------------------------------------------------------------------------------------
// Fisher diagonal over means
// ---------------------------------------------------------------------------------------------

template <typename Scalar>
void rasterize_tile_fisher(int tile, const std::vector<ProjectedSplat<Scalar>>& splats, const TileBins& bins,
                           const PixelState<Scalar>& state, int width, int height,
                           const std::vector<Eigen::Matrix<Scalar, 3, 6>>& mean_maps, Scalar color_weight,
                           std::vector<std::array<Scalar, 3>>& slots) {
  const TileRect r = tile_rect(tile, bins, width, height);
  const int tw = r.x1 - r.x0, th = r.y1 - r.y0;
  const bool with_color = color_weight > Scalar(0);

  // The backward above with a one-hot dL/dD at a single pixel, and separately one-hot dL/drgb_c,
  // evaluated for every pixel at once: each pixel keeps its own "sum behind" per output.
  Scalar T[kTilePixels], S_d[kTilePixels], S_r[kTilePixels], S_g[kTilePixels], S_b[kTilePixels],
      inv_w[kTilePixels], depth[kTilePixels];
  int last[kTilePixels];
  int max_last = -1;
  for (int p = 0; p < kTilePixels; ++p) last[p] = -1;
  for (int ly = 0; ly < th; ++ly)
    for (int lx = 0; lx < tw; ++lx) {
      const int p = ly * kTileSize + lx;
      const int q = (r.y0 + ly) * width + (r.x0 + lx);
      T[p] = state.final_transmittance[q];
      S_d[p] = S_r[p] = S_g[p] = S_b[p] = 0;
      last[p] = state.last_entry[q];
      max_last = std::max(max_last, last[p]);
      inv_w[p] = state.alpha[q] > Scalar(0) ? Scalar(1) / state.alpha[q] : Scalar(0);
      depth[p] = state.depth_m[q];
    }

  const int begin = bins.tile_offsets[tile], end = bins.tile_offsets[tile + 1];
  for (int e = end - 1; e >= begin; --e) {
    const int si = bins.entries[e];
    const ProjectedSplat<Scalar>& s = splats[si];
    std::array<Scalar, 3>& out = slots[slot_of(s, tile, bins)];
    out = {0, 0, 0};
    if (e > max_last) continue;
    const Eigen::Matrix<Scalar, 3, 6>& M = mean_maps[si];
    const int x0 = std::max(s.x0, r.x0), x1 = std::min(s.x1, r.x1);
    const int y0 = std::max(s.y0, r.y0), y1 = std::min(s.y1, r.y1);
    Scalar h0 = 0, h1 = 0, h2 = 0;
    for (int y = y0; y < y1; ++y) {
      const Scalar dy = Scalar(y) + Scalar(0.5) - s.mean_y;
      int p = (y - r.y0) * kTileSize + (x0 - r.x0);
      for (int x = x0; x < x1; ++x, ++p) {
        if (e > last[p]) continue;
        const Scalar dx = Scalar(x) + Scalar(0.5) - s.mean_x;
        Scalar alpha, gauss;
        bool clamped;
        if (!splat_alpha(s, dx, dy, alpha, gauss, clamped)) continue;
        const Scalar ra = Scalar(1) / (Scalar(1) - alpha);
        const Scalar Ti = T[p] * ra;
        const Scalar w = alpha * Ti;
        T[p] = Ti;
        // v = world-mean gradient per unit dL/dalpha: M[:, 0:5] * dalpha/d(mean_x, mean_y, conic).
        Scalar v0 = 0, v1 = 0, v2 = 0;
        if (!clamped) {
          const Scalar da_mx = alpha * (s.conic_a * dx + s.conic_b * dy);
          const Scalar da_my = alpha * (s.conic_b * dx + s.conic_c * dy);
          const Scalar da_a = -Scalar(0.5) * alpha * dx * dx;
          const Scalar da_b = -alpha * dx * dy;
          const Scalar da_c = -Scalar(0.5) * alpha * dy * dy;
          v0 = M(0, 0) * da_mx + M(0, 1) * da_my + M(0, 2) * da_a + M(0, 3) * da_b + M(0, 4) * da_c;
          v1 = M(1, 0) * da_mx + M(1, 1) * da_my + M(1, 2) * da_a + M(1, 3) * da_b + M(1, 4) * da_c;
          v2 = M(2, 0) * da_mx + M(2, 1) * da_my + M(2, 2) * da_a + M(2, 3) * da_b + M(2, 4) * da_c;
        }
        // Depth: dD/dZ = 1/W, dD/dW = -D/W, so the channel value of splat i is (z_i - D) / W.
        const Scalar cg_d = (s.depth_m - depth[p]) * inv_w[p];
        const Scalar dD_dalpha = Ti * cg_d - S_d[p] * ra;
        S_d[p] += w * cg_d;
        const Scalar dD_dz = w * inv_w[p];
        const Scalar m0 = dD_dalpha * v0 + dD_dz * M(0, 5);
        const Scalar m1 = dD_dalpha * v1 + dD_dz * M(1, 5);
        const Scalar m2 = dD_dalpha * v2 + dD_dz * M(2, 5);
        h0 += m0 * m0;
        h1 += m1 * m1;
        h2 += m2 * m2;
        if (with_color) {
          Scalar* S_c[3] = {S_r, S_g, S_b};
          for (int ch = 0; ch < 3; ++ch) {
            const Scalar dC_dalpha = Ti * s.rgb[ch] - S_c[ch][p] * ra;
            S_c[ch][p] += w * s.rgb[ch];
            const Scalar c0 = dC_dalpha * v0, c1 = dC_dalpha * v1, c2 = dC_dalpha * v2;
            h0 += color_weight * c0 * c0;
            h1 += color_weight * c1 * c1;
            h2 += color_weight * c2 * c2;
          }
        }
      }
    }
    out = {h0, h1, h2};
  }
}


template long long rasterize_tile_forward<float>(int, const std::vector<ProjectedSplat<float>>&, const TileBins&,
                                            RenderImagesT<float>&, PixelState<float>&);
template long long rasterize_tile_forward<double>(int, const std::vector<ProjectedSplat<double>>&, const TileBins&,
                                             RenderImagesT<double>&, PixelState<double>&);
template void rasterize_tile_backward<float>(int, const std::vector<ProjectedSplat<float>>&, const TileBins&,
                                             const PixelState<float>&, const RenderImagesT<float>&, std::vector<SplatGradient<float>>&);
template void rasterize_tile_backward<double>(int, const std::vector<ProjectedSplat<double>>&, const TileBins&,
                                              const PixelState<double>&, const RenderImagesT<double>&, std::vector<SplatGradient<double>>&);
template void rasterize_tile_fisher<float>(int, const std::vector<ProjectedSplat<float>>&, const TileBins&,
                                           const PixelState<float>&, int, int,
                                           const std::vector<Eigen::Matrix<float, 3, 6>>&, float,
                                           std::vector<std::array<float, 3>>&);
template void rasterize_tile_fisher<double>(int, const std::vector<ProjectedSplat<double>>&, const TileBins&,
                                            const PixelState<double>&, int, int,
                                            const std::vector<Eigen::Matrix<double, 3, 6>>&, double,
                                            std::vector<std::array<double, 3>>&);

}  // namespace agdds::splat::detail
