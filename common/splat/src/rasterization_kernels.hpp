#pragma once
// The three tile kernels (forward, backward, Fisher), written once against a lane pack L
// (lanes.hpp: 4 float lanes in one tile row, 1 double lane; lanes_avx2.hpp: 8 float lanes over
// 4 columns x 2 rows). Included by rasterization.cpp (baseline x86-64) and rasterization_avx2.cpp
// (compiled with -mavx2), so everything here has internal linkage and takes raw pointers: no
// inline function compiled for AVX2 can be merged by the linker into code that runs on a CPU
// without it. Internal to agdds_splat.

#include "splat_types.hpp"

namespace agdds::splat::detail {

// The kernels' inputs and outputs: plain aggregates, no member functions.
/// What a kernel reads and writes, as raw pointers (see the top of this file).
template <typename Scalar>
struct TileJob {
  const ProjectedSplat<Scalar>* splats;
  const int* entries;       ///< TileBins::entries
  const int* tile_offsets;  ///< TileBins::tile_offsets
  int tiles_x, width, height;
};

/// Output pointers of the forward, each an image of width x height (rgb interleaved).
template <typename Scalar>
struct ForwardOut {
  Scalar *rgb, *depth_m, *alpha, *target;
  Scalar *final_transmittance, *state_alpha, *state_depth_m;
  int* last_entry;
};

/// What the forward left per pixel (PixelState), each an image of width x height.
template <typename Scalar>
struct StateIn {
  const Scalar *final_transmittance, *alpha, *depth_m;
  const int* last_entry;
};

/// dL/d(rendered channels); a null channel means zero.
template <typename Scalar>
struct GradIn {
  const Scalar *rgb, *depth_m, *alpha, *target;
};

// rasterization_avx2.cpp: the kernels below on LanesAvx2 (call only where the CPU has AVX2).
long long tile_forward_avx2(int tile, const TileJob<float>& job, const ForwardOut<float>& out);
void tile_backward_avx2(int tile, const TileJob<float>& job, const StateIn<float>& state, const GradIn<float>& grad,
                        SplatGradient<float>* slots);
void tile_fisher_avx2(int tile, const TileJob<float>& job, const StateIn<float>& state, const float* mean_maps,
                      float color_weight, float* slots);

namespace {

constexpr int kTilePixels = kTileSize * kTileSize;
constexpr int kPrefetchAhead = 8;

inline int imin(int a, int b) { return a < b ? a : b; }
inline int imax(int a, int b) { return a > b ? a : b; }

/// The pixel rectangle of a tile, clipped to the image.
struct TileRect {
  int x0, y0, x1, y1;
};

template <typename Scalar>
TileRect tile_rect(int tile, const TileJob<Scalar>& job) {
  const int tx = tile % job.tiles_x, ty = tile / job.tiles_x;
  return {tx * kTileSize, ty * kTileSize, imin((tx + 1) * kTileSize, job.width), imin((ty + 1) * kTileSize, job.height)};
}

/// Where pixel (lx, ly) of a tile lives in the kernels' tile buffers: groups of L::kCols columns
/// by L::kRows rows are contiguous, so one load fetches a whole lane group.
template <typename L>
inline int tile_index(int lx, int ly) {
  constexpr int R = L::kRows, C = L::kCols;
  return (ly / R) * (kTileSize * R) + (lx / C) * (C * R) + (ly % R) * C + (lx % C);
}

/// One lane group (kCols adjacent columns of kRows adjacent rows), as seen by one splat:
/// everything the kernels need about alpha there, computed once by the same code for every pass
/// so forward, backward and Fisher make identical decisions.
template <typename L>
struct SplatLanes {
  typename L::V dx;     ///< pixel centre minus splat centre, x
  typename L::V alpha;  ///< min(0.99, opacity exp(-sigma))
  typename L::V gauss;  ///< exp(-sigma)
  typename L::M live;   ///< inside the splat's pixel box and alpha >= 1/255
  typename L::M free;   ///< alpha not capped at 0.99 (the cap has zero derivative)
};

/// Evaluates splat s on the group at local column g; dy is each lane's row offset and rows_in
/// says which lanes' rows lie in the splat's box.
template <typename L>
inline SplatLanes<L> splat_lanes(const ProjectedSplat<typename L::Scalar>& s, int tile_x0, int g, int lx0, int lx1,
                                 typename L::V dy, typename L::M rows_in) {
  using Scalar = typename L::Scalar;
  SplatLanes<L> o;
  const typename L::M lx = L::lane_col() + g;
  // Pixel centre at column + 0.5.
  o.dx = L::to_scalar(lx) + (Scalar(tile_x0) + Scalar(0.5) - s.mean_x);
  const typename L::V dx = o.dx;
  // sigma = 0.5 (a dx^2 + c dy^2) + b dx dy, grouped so the per-lane chain is short.
  const typename L::V sigma = dx * (Scalar(0.5) * s.conic_a * dx + s.conic_b * dy) + Scalar(0.5) * s.conic_c * dy * dy;
  // Lanes far outside the splat would reach denormal alphas (slow on x86); they are dead anyway
  // (sigma > max_sigma <= ln 255), so cap sigma where exp stays comfortably normal.
  o.gauss = L::exp_neg(sigma < Scalar(20) ? sigma : L::broadcast(Scalar(20)));
  const typename L::V a = s.opacity * o.gauss;
  o.live = (lx >= lx0) & (lx < lx1) & rows_in & (sigma <= s.max_sigma) & (a >= Scalar(kMinAlpha));
  o.free = a <= Scalar(kMaxAlpha);
  o.alpha = o.free ? a : L::broadcast(Scalar(kMaxAlpha));
  return o;
}

/// The lane rows of the group whose first row is local row ly: their offsets from the splat's
/// centre (pixel centre at row + 0.5) and which of them lie in [y0, y1) (global rows).
template <typename L>
struct GroupRows {
  typename L::V dy;
  typename L::M in;
};

template <typename L>
inline GroupRows<L> group_rows(int tile_y0, int ly, int y0, int y1, typename L::Scalar mean_y) {
  using Scalar = typename L::Scalar;
  const int y = tile_y0 + ly;
  if constexpr (L::kRows == 1) {
    // The whole group is one row of the box: the same arithmetic as a scalar row offset.
    return {L::broadcast(Scalar(y) + Scalar(0.5) - mean_y), L::broadcast_int(-1)};
  } else {
    const typename L::M rows = L::lane_row() + y;
    // (row + 0.5) - mean, as the one-row case, so every lane path renders the same bits.
    return {(L::to_scalar(rows) + Scalar(0.5)) - mean_y, (rows >= y0) & (rows < y1)};
  }
}

/// Index of tile (tx, ty) within the tile box of a splat: its slot is slot_offset + this.
template <typename Scalar>
inline int slot_of(const ProjectedSplat<Scalar>& s, int tile, int tiles_x) {
  const int tx = tile % tiles_x, ty = tile / tiles_x;
  return s.slot_offset + (ty - s.ty0) * (s.tx1 - s.tx0) + (tx - s.tx0);
}

/// First local row of the group holding local row ly.
template <typename L>
inline int group_row_start(int ly) {
  return ly - ly % L::kRows;
}

// ---------------------------------------------------------------------------------------------
// Forward
// ---------------------------------------------------------------------------------------------

template <typename L>
long long tile_forward(int tile, const TileJob<typename L::Scalar>& job, const ForwardOut<typename L::Scalar>& out) {
  using Scalar = typename L::Scalar;
  using V = typename L::V;
  using M = typename L::M;
  constexpr int kC = L::kCols, kR = L::kRows;
  const TileRect r = tile_rect(tile, job);
  const int tw = r.x1 - r.x0, th = r.y1 - r.y0;

  // A pixel is done once T < 1e-4; done pixels fail the `live` test, so no separate flag. Pixels
  // of the buffers outside the image stay at T = 1 but no splat's box reaches them.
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

  const int begin = job.tile_offsets[tile], end = job.tile_offsets[tile + 1];
  for (int e = begin; e < end && active > 0; ++e) {
    // Tile lists index splats in depth order, i.e. randomly in memory: fetch ahead.
    if (e + kPrefetchAhead < end) __builtin_prefetch(&job.splats[job.entries[e + kPrefetchAhead]]);
    const ProjectedSplat<Scalar>& s = job.splats[job.entries[e]];
    const int lx0 = imax(s.x0, r.x0) - r.x0, lx1 = imin(s.x1, r.x1) - r.x0;
    const int y0 = imax(s.y0, r.y0), y1 = imin(s.y1, r.y1);
    const M entry = L::broadcast_int(e);
    for (int ly = group_row_start<L>(y0 - r.y0); ly < y1 - r.y0; ly += kR) {
      const GroupRows<L> rows = group_rows<L>(r.y0, ly, y0, y1, s.mean_y);
      for (int g = lx0 & ~(kC - 1); g < lx1; g += kC) {
        const int p = ly * kTileSize + g * kR;
        const V Tp = L::load(T + p);
        // Deep tiles are mostly done pixels: skip groups with none left before paying the exp.
        const M open = Tp >= min_t;
        if (!L::any(open)) continue;
        const SplatLanes<L> a = splat_lanes<L>(s, r.x0, g, lx0, lx1, rows.dy, rows.in);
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
      const int p = tile_index<L>(lx, ly);
      const int q = (r.y0 + ly) * job.width + (r.x0 + lx);
      out.rgb[3 * q + 0] = acc_r[p];
      out.rgb[3 * q + 1] = acc_g[p];
      out.rgb[3 * q + 2] = acc_b[p];
      out.depth_m[q] = acc_w[p] > Scalar(0) ? acc_z[p] / acc_w[p] : Scalar(0);
      out.alpha[q] = acc_w[p];
      out.target[q] = acc_t[p];
      out.final_transmittance[q] = T[p];
      out.last_entry[q] = last[p];
      out.state_alpha[q] = out.alpha[q];
      out.state_depth_m[q] = out.depth_m[q];
    }
  return L::sum(blends);
}

// ---------------------------------------------------------------------------------------------
// Backward
// ---------------------------------------------------------------------------------------------

template <typename L>
void tile_backward(int tile, const TileJob<typename L::Scalar>& job, const StateIn<typename L::Scalar>& state,
                   const GradIn<typename L::Scalar>& grad, SplatGradient<typename L::Scalar>* slots) {
  using Scalar = typename L::Scalar;
  using V = typename L::V;
  using M = typename L::M;
  constexpr int kC = L::kCols, kR = L::kRows;
  const TileRect r = tile_rect(tile, job);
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
      const int p = tile_index<L>(lx, ly);
      const int q = (r.y0 + ly) * job.width + (r.x0 + lx);
      T[p] = state.final_transmittance[q];
      last[p] = state.last_entry[q];
      max_last = imax(max_last, last[p]);
      g_r[p] = grad.rgb == nullptr ? Scalar(0) : grad.rgb[3 * q + 0];
      g_g[p] = grad.rgb == nullptr ? Scalar(0) : grad.rgb[3 * q + 1];
      g_b[p] = grad.rgb == nullptr ? Scalar(0) : grad.rgb[3 * q + 2];
      g_t[p] = grad.target == nullptr ? Scalar(0) : grad.target[q];
      const Scalar gA = grad.alpha == nullptr ? Scalar(0) : grad.alpha[q];
      const Scalar gD = grad.depth_m == nullptr ? Scalar(0) : grad.depth_m[q];
      const Scalar W = state.alpha[q];
      if (W > Scalar(0)) {
        g_z[p] = gD / W;
        g_one[p] = gA - gD * state.depth_m[q] / W;
      } else {
        g_one[p] = gA;
      }
    }
  const V zero = L::broadcast(Scalar(0));

  const int begin = job.tile_offsets[tile], end = job.tile_offsets[tile + 1];
  for (int e = end - 1; e >= begin; --e) {
    if (e - kPrefetchAhead >= begin) __builtin_prefetch(&job.splats[job.entries[e - kPrefetchAhead]]);
    const ProjectedSplat<Scalar>& s = job.splats[job.entries[e]];
    SplatGradient<Scalar>& out = slots[slot_of(s, tile, job.tiles_x)];
    out = SplatGradient<Scalar>{};
    if (e > max_last) continue;
    const int lx0 = imax(s.x0, r.x0) - r.x0, lx1 = imin(s.x1, r.x1) - r.x0;
    const int y0 = imax(s.y0, r.y0), y1 = imin(s.y1, r.y1);
    const Scalar qa = s.conic_a, qb = s.conic_b, qc = s.conic_c;
    const M entry = L::broadcast_int(e);
    // Lane-wise partial sums. With ds = dL/dsigma and d = (dx, dy), the conic and mean gradients
    // are moments of ds: d conic = 0.5 sum(dx^2 ds), sum(dx dy ds), 0.5 sum(dy^2 ds); d mean =
    // -(a sum(dx ds) + b sum(dy ds), b sum(dx ds) + c sum(dy ds)). dy is constant along a lane's
    // row, so a group row only needs sum(dx^2 ds), sum(dx ds), sum(ds), folded with dy once.
    V m_xx = zero, m_x = zero, m_xy = zero, m_y = zero, m_yy = zero;
    V acc_o = zero, acc_r = zero, acc_g = zero, acc_b = zero, acc_z = zero, acc_t = zero;
    for (int ly = group_row_start<L>(y0 - r.y0); ly < y1 - r.y0; ly += kR) {
      const GroupRows<L> rows = group_rows<L>(r.y0, ly, y0, y1, s.mean_y);
      const V dy = rows.dy;
      V row_x = zero, row_1 = zero;
      for (int g = lx0 & ~(kC - 1); g < lx1; g += kC) {
        const int p = ly * kTileSize + g * kR;
        // Skip groups whose pixels all stopped compositing in front of this splat.
        const M reached = entry <= L::load(last + p);
        if (!L::any(reached)) continue;
        const SplatLanes<L> a = splat_lanes<L>(s, r.x0, g, lx0, lx1, dy, rows.in);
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

/// mean_maps: 18 values per splat, the column-major 3 x 6 map of mean_gradient_map.
template <typename L>
void tile_fisher(int tile, const TileJob<typename L::Scalar>& job, const StateIn<typename L::Scalar>& state,
                 const typename L::Scalar* mean_maps, typename L::Scalar color_weight, typename L::Scalar* slots) {
  using Scalar = typename L::Scalar;
  using V = typename L::V;
  using M = typename L::M;
  constexpr int kC = L::kCols, kR = L::kRows;
  const TileRect r = tile_rect(tile, job);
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
      const int p = tile_index<L>(lx, ly);
      const int q = (r.y0 + ly) * job.width + (r.x0 + lx);
      T[p] = state.final_transmittance[q];
      last[p] = state.last_entry[q];
      max_last = imax(max_last, last[p]);
      inv_w[p] = state.alpha[q] > Scalar(0) ? Scalar(1) / state.alpha[q] : Scalar(0);
      depth[p] = state.depth_m[q];
    }
  const V zero = L::broadcast(Scalar(0));

  const int begin = job.tile_offsets[tile], end = job.tile_offsets[tile + 1];
  for (int e = end - 1; e >= begin; --e) {
    if (e - kPrefetchAhead >= begin) __builtin_prefetch(&job.splats[job.entries[e - kPrefetchAhead]]);
    const int si = job.entries[e];
    const ProjectedSplat<Scalar>& s = job.splats[si];
    Scalar* out = slots + 3 * slot_of(s, tile, job.tiles_x);
    out[0] = out[1] = out[2] = 0;
    if (e > max_last) continue;
    const Scalar* Mg = mean_maps + 18 * si;  // Mg[i + 3 j] is row i, column j
    const int lx0 = imax(s.x0, r.x0) - r.x0, lx1 = imin(s.x1, r.x1) - r.x0;
    const int y0 = imax(s.y0, r.y0), y1 = imin(s.y1, r.y1);
    const Scalar qa = s.conic_a, qb = s.conic_b, qc = s.conic_c;
    const M entry = L::broadcast_int(e);
    V h0 = zero, h1 = zero, h2 = zero;
    for (int ly = group_row_start<L>(y0 - r.y0); ly < y1 - r.y0; ly += kR) {
      const GroupRows<L> rows = group_rows<L>(r.y0, ly, y0, y1, s.mean_y);
      const V dy = rows.dy;
      for (int g = lx0 & ~(kC - 1); g < lx1; g += kC) {
        const int p = ly * kTileSize + g * kR;
        const M reached = entry <= L::load(last + p);
        if (!L::any(reached)) continue;
        const SplatLanes<L> a = splat_lanes<L>(s, r.x0, g, lx0, lx1, dy, rows.in);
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
        const V v0 = Mg[0] * da_mx + Mg[3] * da_my + Mg[6] * da_a + Mg[9] * da_b + Mg[12] * da_c;
        const V v1 = Mg[1] * da_mx + Mg[4] * da_my + Mg[7] * da_a + Mg[10] * da_b + Mg[13] * da_c;
        const V v2 = Mg[2] * da_mx + Mg[5] * da_my + Mg[8] * da_a + Mg[11] * da_b + Mg[14] * da_c;
        // Depth: dD/dZ = 1/W, dD/dW = -D/W, so the channel value of the splat is (z - D) / W.
        const V iw = L::load(inv_w + p);
        const V cg_d = (s.depth_m - L::load(depth + p)) * iw;
        const V Sd = L::load(S_d + p);
        const V dD_dalpha = Ti * cg_d - Sd * ra;
        L::store(S_d + p, Sd + w * cg_d);
        const V dD_dz = w * iw;
        const V g0 = dD_dalpha * v0 + dD_dz * Mg[15];
        const V g1 = dD_dalpha * v1 + dD_dz * Mg[16];
        const V g2 = dD_dalpha * v2 + dD_dz * Mg[17];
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
    out[0] = L::sum(h0);
    out[1] = L::sum(h1);
    out[2] = L::sum(h2);
  }
}

}  // namespace
}  // namespace agdds::splat::detail
