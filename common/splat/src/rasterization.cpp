#include "rasterization.hpp"

#include <algorithm>
#include <cmath>

#include "lanes.hpp"

namespace agdds::splat::detail {

namespace {

constexpr int kTilePixels = kTileSize * kTileSize;
constexpr int kPrefetchAhead = 8;
// Lane groups start at multiples of the lane count, so a tile row holds whole groups.
static_assert(kTileSize % Lanes<float>::kCount == 0 && kTileSize % Lanes<double>::kCount == 0);

/// The pixel rectangle of a tile, clipped to the image.
struct TileRect {
  int x0, y0, x1, y1;
};

TileRect tile_rect(int tile, const TileBins& bins, int width, int height) {
  const int tx = tile % bins.tiles_x, ty = tile / bins.tiles_x;
  return {tx * kTileSize, ty * kTileSize, std::min((tx + 1) * kTileSize, width), std::min((ty + 1) * kTileSize, height)};
}

/// One group of L::kCount adjacent pixels of a tile row, as seen by one splat: everything the
/// kernels need about alpha there, computed once by the same code for every pass so forward,
/// backward and Fisher make identical decisions.
template <typename Scalar>
struct SplatLanes {
  using L = Lanes<Scalar>;
  typename L::V dx;     ///< pixel centre minus splat centre, x
  typename L::V alpha;  ///< min(0.99, opacity exp(-sigma))
  typename L::V gauss;  ///< exp(-sigma)
  typename L::M live;   ///< inside the row segment [lx0, lx1) and alpha >= 1/255
  typename L::M free;   ///< alpha not capped at 0.99 (the cap has zero derivative)
};

/// Evaluates splat s on the pixel group starting at local column g of a row with offset dy.
template <typename Scalar>
inline SplatLanes<Scalar> splat_lanes(const ProjectedSplat<Scalar>& s, int tile_x0, int g, int lx0, int lx1,
                                      Scalar dy) {
  using L = Lanes<Scalar>;
  SplatLanes<Scalar> o;
  const typename L::M lx = L::iota() + g;
  // Pixel centre at column + 0.5.
  o.dx = L::to_scalar(lx) + (Scalar(tile_x0) + Scalar(0.5) - s.mean_x);
  const typename L::V dx = o.dx;
  // sigma = 0.5 (a dx^2 + c dy^2) + b dx dy, grouped so the per-lane chain is short.
  const typename L::V sigma = dx * (Scalar(0.5) * s.conic_a * dx + s.conic_b * dy) + Scalar(0.5) * s.conic_c * dy * dy;
  // Lanes far outside the splat would reach denormal alphas (slow on x86); they are dead anyway
  // (sigma > max_sigma <= ln 255), so cap sigma where exp stays comfortably normal.
  o.gauss = L::exp_neg(sigma < Scalar(20) ? sigma : L::broadcast(Scalar(20)));
  const typename L::V a = s.opacity * o.gauss;
  o.live = (lx >= lx0) & (lx < lx1) & (sigma <= s.max_sigma) & (a >= Scalar(kMinAlpha));
  o.free = a <= Scalar(kMaxAlpha);
  o.alpha = o.free ? a : L::broadcast(Scalar(kMaxAlpha));
  return o;
}

template <typename Scalar>
inline Scalar row_offset(int row, Scalar mean) {
  return Scalar(row) + Scalar(0.5) - mean;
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
  using L = Lanes<Scalar>;
  using V = typename L::V;
  using M = typename L::M;
  constexpr int kL = L::kCount;
  const int width = out.width;
  const TileRect r = tile_rect(tile, bins, width, out.height);
  const int tw = r.x1 - r.x0, th = r.y1 - r.y0;

  // A pixel is done once T < 1e-4; done pixels fail the `live` test, so no separate flag.
  alignas(64) Scalar T[kTilePixels], acc_r[kTilePixels], acc_g[kTilePixels], acc_b[kTilePixels],
      acc_z[kTilePixels], acc_w[kTilePixels], acc_t[kTilePixels];
  alignas(64) int last[kTilePixels];
  for (int p = 0; p < kTilePixels; ++p) {
    T[p] = 1;
    acc_r[p] = acc_g[p] = acc_b[p] = acc_z[p] = acc_w[p] = acc_t[p] = 0;
    last[p] = -1;
  }
  const V zero = L::broadcast(Scalar(0)), min_t = L::broadcast(Scalar(kMinTransmittance));
  M blends = L::broadcast_int(0), done = L::broadcast_int(0);  // per-lane counters
  int active = tw * th;

  const int begin = bins.tile_offsets[tile], end = bins.tile_offsets[tile + 1];
  for (int e = begin; e < end && active > 0; ++e) {
    // Tile lists index splats in depth order, i.e. randomly in memory: fetch ahead.
    if (e + kPrefetchAhead < end) __builtin_prefetch(&splats[bins.entries[e + kPrefetchAhead]]);
    const ProjectedSplat<Scalar>& s = splats[bins.entries[e]];
    const int lx0 = std::max(s.x0, r.x0) - r.x0, lx1 = std::min(s.x1, r.x1) - r.x0;
    const int y0 = std::max(s.y0, r.y0), y1 = std::min(s.y1, r.y1);
    const M entry = L::broadcast_int(e);
    for (int y = y0; y < y1; ++y) {
      const int row = (y - r.y0) * kTileSize;
      const Scalar dy = row_offset(y, s.mean_y);
      for (int g = lx0 & ~(kL - 1); g < lx1; g += kL) {
        const int p = row + g;
        const V Tp = L::load(T + p);
        // Deep tiles are mostly done pixels: skip groups with none left before paying the exp.
        const M open = Tp >= min_t;
        if (!L::any(open)) continue;
        const SplatLanes<Scalar> a = splat_lanes(s, r.x0, g, lx0, lx1, dy);
        const M live = a.live & open;
        const V w = live ? a.alpha * Tp : zero;
        L::store(acc_r + p, L::load(acc_r + p) + w * s.rgb[0]);
        L::store(acc_g + p, L::load(acc_g + p) + w * s.rgb[1]);
        L::store(acc_b + p, L::load(acc_b + p) + w * s.rgb[2]);
        L::store(acc_z + p, L::load(acc_z + p) + w * s.depth_m);
        L::store(acc_w + p, L::load(acc_w + p) + w);
        L::store(acc_t + p, L::load(acc_t + p) + w * s.target);
        const V Tn = live ? Tp * (Scalar(1) - a.alpha) : Tp;
        L::store(T + p, Tn);
        L::store(last + p, live ? entry : L::load(last + p));
        blends += L::ones(live);
        done += L::ones(live & (Tn < min_t));
      }
    }
    active = tw * th - L::sum(done);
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
  return L::sum(blends);
}

// ---------------------------------------------------------------------------------------------
// Backward
// ---------------------------------------------------------------------------------------------

template <typename Scalar>
void rasterize_tile_backward(int tile, const std::vector<ProjectedSplat<Scalar>>& splats, const TileBins& bins,
                             const PixelState<Scalar>& state, const RenderImagesT<Scalar>& grad,
                             std::vector<SplatGradient<Scalar>>& slots) {
  using L = Lanes<Scalar>;
  using V = typename L::V;
  using M = typename L::M;
  constexpr int kL = L::kCount;
  const int width = grad.width;
  const TileRect r = tile_rect(tile, bins, width, grad.height);
  const int tw = r.x1 - r.x0, th = r.y1 - r.y0;

  // Per pixel: transmittance walked back to front, the sum behind the current splat of
  // w_j * (dL/dpixel . channels_j), and dL/d(channel) for the six composited channels
  // (r, g, b, z, 1, target). Expected depth D = Z / W with Z = sum z w and W = sum w = alpha, so
  // dL/dZ = g_D / W and dL/dW = g_A - g_D D / W.
  alignas(64) Scalar T[kTilePixels], S[kTilePixels], g_r[kTilePixels], g_g[kTilePixels], g_b[kTilePixels],
      g_z[kTilePixels], g_one[kTilePixels], g_t[kTilePixels];
  alignas(64) int last[kTilePixels];
  int max_last = -1;
  for (int p = 0; p < kTilePixels; ++p) {
    last[p] = -1;
    T[p] = S[p] = g_r[p] = g_g[p] = g_b[p] = g_z[p] = g_one[p] = g_t[p] = 0;
  }
  for (int ly = 0; ly < th; ++ly)
    for (int lx = 0; lx < tw; ++lx) {
      const int p = ly * kTileSize + lx;
      const int q = (r.y0 + ly) * width + (r.x0 + lx);
      T[p] = state.final_transmittance[q];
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
        g_one[p] = gA;
      }
    }
  const V zero = L::broadcast(Scalar(0));

  const int begin = bins.tile_offsets[tile], end = bins.tile_offsets[tile + 1];
  for (int e = end - 1; e >= begin; --e) {
    if (e - kPrefetchAhead >= begin) __builtin_prefetch(&splats[bins.entries[e - kPrefetchAhead]]);
    const ProjectedSplat<Scalar>& s = splats[bins.entries[e]];
    SplatGradient<Scalar>& out = slots[slot_of(s, tile, bins)];
    out.set_zero();
    if (e > max_last) continue;
    const int lx0 = std::max(s.x0, r.x0) - r.x0, lx1 = std::min(s.x1, r.x1) - r.x0;
    const int y0 = std::max(s.y0, r.y0), y1 = std::min(s.y1, r.y1);
    const Scalar qa = s.conic_a, qb = s.conic_b, qc = s.conic_c;
    const M entry = L::broadcast_int(e);
    // Lane-wise partial sums. With ds = dL/dsigma and d = (dx, dy), the conic and mean gradients
    // are moments of ds: d conic = 0.5 sum(dx^2 ds), sum(dx dy ds), 0.5 sum(dy^2 ds); d mean =
    // -(a sum(dx ds) + b sum(dy ds), b sum(dx ds) + c sum(dy ds)). dy is constant along a row, so
    // a row only needs sum(dx^2 ds), sum(dx ds), sum(ds), folded with dy once per row.
    V m_xx = zero, m_x = zero, m_xy = zero, m_y = zero, m_yy = zero;
    V acc_o = zero, acc_r = zero, acc_g = zero, acc_b = zero, acc_z = zero, acc_t = zero;
    for (int y = y0; y < y1; ++y) {
      const int row = (y - r.y0) * kTileSize;
      const Scalar dy = row_offset(y, s.mean_y);
      V row_x = zero, row_1 = zero;
      for (int g = lx0 & ~(kL - 1); g < lx1; g += kL) {
        const int p = row + g;
        // Skip groups whose pixels all stopped compositing in front of this splat.
        const M reached = entry <= L::load(last + p);
        if (!L::any(reached)) continue;
        const SplatLanes<Scalar> a = splat_lanes(s, r.x0, g, lx0, lx1, dy);
        const M live = a.live & reached;
        const V ra = Scalar(1) / (Scalar(1) - a.alpha);
        const V Tp = L::load(T + p);
        const V Ti = Tp * ra;
        const V w = live ? a.alpha * Ti : zero;
        const V gr = L::load(g_r + p), gg = L::load(g_g + p), gb = L::load(g_b + p), gz = L::load(g_z + p),
                gt = L::load(g_t + p);
        acc_r += w * gr;
        acc_g += w * gg;
        acc_b += w * gb;
        acc_z += w * gz;
        acc_t += w * gt;
        const V cg = s.rgb[0] * gr + s.rgb[1] * gg + s.rgb[2] * gb + s.depth_m * gz + L::load(g_one + p) +
                     s.target * gt;
        const V Sp = L::load(S + p);
        const V dL_dalpha = (live & a.free) ? Ti * cg - Sp * ra : zero;
        L::store(S + p, Sp + w * cg);
        L::store(T + p, live ? Ti : Tp);
        acc_o += a.gauss * dL_dalpha;
        const V ds = -(a.alpha * dL_dalpha);
        const V ds_x = ds * a.dx;
        m_xx += ds_x * a.dx;
        row_x += ds_x;
        row_1 += ds;
      }
      m_x += row_x;
      m_xy += dy * row_x;
      m_y += dy * row_1;
      m_yy += (dy * dy) * row_1;
    }
    const Scalar sxx = L::sum(m_xx), sx = L::sum(m_x), sxy = L::sum(m_xy), sy = L::sum(m_y), syy = L::sum(m_yy);
    out.conic_a = Scalar(0.5) * sxx;
    out.conic_b = sxy;
    out.conic_c = Scalar(0.5) * syy;
    // sigma depends on the mean through d = pixel - mean.
    out.mean_x = -(qa * sx + qb * sy);
    out.mean_y = -(qb * sx + qc * sy);
    out.opacity = L::sum(acc_o);
    out.rgb[0] = L::sum(acc_r);
    out.rgb[1] = L::sum(acc_g);
    out.rgb[2] = L::sum(acc_b);
    out.depth_m = L::sum(acc_z);
    out.target = L::sum(acc_t);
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
  using L = Lanes<Scalar>;
  using V = typename L::V;
  using M = typename L::M;
  constexpr int kL = L::kCount;
  const TileRect r = tile_rect(tile, bins, width, height);
  const int tw = r.x1 - r.x0, th = r.y1 - r.y0;
  const bool with_color = color_weight > Scalar(0);

  // The backward above with a one-hot dL/dD at a single pixel, and separately one-hot dL/drgb_c,
  // evaluated for every pixel at once: each pixel keeps its own "sum behind" per output.
  alignas(64) Scalar T[kTilePixels], S_d[kTilePixels], S_r[kTilePixels], S_g[kTilePixels], S_b[kTilePixels],
      inv_w[kTilePixels], depth[kTilePixels];
  alignas(64) int last[kTilePixels];
  int max_last = -1;
  for (int p = 0; p < kTilePixels; ++p) {
    last[p] = -1;
    T[p] = S_d[p] = S_r[p] = S_g[p] = S_b[p] = inv_w[p] = depth[p] = 0;
  }
  for (int ly = 0; ly < th; ++ly)
    for (int lx = 0; lx < tw; ++lx) {
      const int p = ly * kTileSize + lx;
      const int q = (r.y0 + ly) * width + (r.x0 + lx);
      T[p] = state.final_transmittance[q];
      last[p] = state.last_entry[q];
      max_last = std::max(max_last, last[p]);
      inv_w[p] = state.alpha[q] > Scalar(0) ? Scalar(1) / state.alpha[q] : Scalar(0);
      depth[p] = state.depth_m[q];
    }
  const V zero = L::broadcast(Scalar(0));

  const int begin = bins.tile_offsets[tile], end = bins.tile_offsets[tile + 1];
  for (int e = end - 1; e >= begin; --e) {
    if (e - kPrefetchAhead >= begin) __builtin_prefetch(&splats[bins.entries[e - kPrefetchAhead]]);
    const int si = bins.entries[e];
    const ProjectedSplat<Scalar>& s = splats[si];
    std::array<Scalar, 3>& out = slots[slot_of(s, tile, bins)];
    out = {0, 0, 0};
    if (e > max_last) continue;
    const Eigen::Matrix<Scalar, 3, 6>& Mg = mean_maps[si];
    const int lx0 = std::max(s.x0, r.x0) - r.x0, lx1 = std::min(s.x1, r.x1) - r.x0;
    const int y0 = std::max(s.y0, r.y0), y1 = std::min(s.y1, r.y1);
    const Scalar qa = s.conic_a, qb = s.conic_b, qc = s.conic_c;
    const M entry = L::broadcast_int(e);
    V h0 = zero, h1 = zero, h2 = zero;
    for (int y = y0; y < y1; ++y) {
      const int row = (y - r.y0) * kTileSize;
      const Scalar dy = row_offset(y, s.mean_y);
      for (int g = lx0 & ~(kL - 1); g < lx1; g += kL) {
        const int p = row + g;
        const M reached = entry <= L::load(last + p);
        if (!L::any(reached)) continue;
        const SplatLanes<Scalar> a = splat_lanes(s, r.x0, g, lx0, lx1, dy);
        const M live = a.live & reached;
        const V ra = Scalar(1) / (Scalar(1) - a.alpha);
        const V Ti = L::load(T + p) * ra;
        const V w = live ? a.alpha * Ti : zero;
        L::store(T + p, live ? Ti : L::load(T + p));
        // v = world-mean gradient per unit dL/dalpha: M[:, 0:5] * dalpha/d(mean_x, mean_y, conic).
        const V ga = (live & a.free) ? a.alpha : zero;
        const V dx = a.dx;
        const V da_mx = ga * (qa * dx + qb * dy);
        const V da_my = ga * (qb * dx + qc * dy);
        const V da_a = Scalar(-0.5) * ga * dx * dx;
        const V da_b = -(ga * dx * dy);
        const V da_c = Scalar(-0.5) * dy * dy * ga;
        const V v0 = Mg(0, 0) * da_mx + Mg(0, 1) * da_my + Mg(0, 2) * da_a + Mg(0, 3) * da_b + Mg(0, 4) * da_c;
        const V v1 = Mg(1, 0) * da_mx + Mg(1, 1) * da_my + Mg(1, 2) * da_a + Mg(1, 3) * da_b + Mg(1, 4) * da_c;
        const V v2 = Mg(2, 0) * da_mx + Mg(2, 1) * da_my + Mg(2, 2) * da_a + Mg(2, 3) * da_b + Mg(2, 4) * da_c;
        // Depth: dD/dZ = 1/W, dD/dW = -D/W, so the channel value of the splat is (z - D) / W.
        const V iw = L::load(inv_w + p);
        const V cg_d = (s.depth_m - L::load(depth + p)) * iw;
        const V Sd = L::load(S_d + p);
        const V dD_dalpha = Ti * cg_d - Sd * ra;
        L::store(S_d + p, Sd + w * cg_d);
        const V dD_dz = w * iw;
        const V g0 = dD_dalpha * v0 + dD_dz * Mg(0, 5);
        const V g1 = dD_dalpha * v1 + dD_dz * Mg(1, 5);
        const V g2 = dD_dalpha * v2 + dD_dz * Mg(2, 5);
        V sq0 = g0 * g0, sq1 = g1 * g1, sq2 = g2 * g2;
        if (with_color) {
          const V Sr = L::load(S_r + p), Sg = L::load(S_g + p), Sb = L::load(S_b + p);
          const V dr = Ti * s.rgb[0] - Sr * ra, dg = Ti * s.rgb[1] - Sg * ra, db = Ti * s.rgb[2] - Sb * ra;
          L::store(S_r + p, Sr + w * s.rgb[0]);
          L::store(S_g + p, Sg + w * s.rgb[1]);
          L::store(S_b + p, Sb + w * s.rgb[2]);
          const V c2 = color_weight * (dr * dr + dg * dg + db * db);
          sq0 += c2 * v0 * v0;
          sq1 += c2 * v1 * v1;
          sq2 += c2 * v2 * v2;
        }
        // v vanishes off `live`, but dD_dz and the recovered T do not: mask the whole pixel.
        h0 += live ? sq0 : zero;
        h1 += live ? sq1 : zero;
        h2 += live ? sq2 : zero;
      }
    }
    out = {L::sum(h0), L::sum(h1), L::sum(h2)};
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
