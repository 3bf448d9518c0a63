#pragma once
// Stage 3 of the splatting pipeline: per-tile front-to-back alpha compositing, its exact
// backward, and the per-pixel squared mean gradients of the Fisher diagonal (a backward variant).
// Each kernel handles one tile and touches only that tile's pixels and that tile's slots, so tiles
// run on any thread without races. Internal to agdds_splat.

#include <array>
#include <vector>

#include "agdds/splat/render_images.hpp"
#include "projection.hpp"
#include "tile_binning.hpp"

namespace agdds::splat::detail {

/// What the forward leaves per pixel for the backward passes.
template <typename Scalar>
struct PixelState {
  std::vector<Scalar> final_transmittance;
  std::vector<int> last_entry;  ///< index into TileBins::entries of the last composited splat, -1 if none
  std::vector<Scalar> alpha;    ///< copies of the rendered alpha and expected depth, which the
  std::vector<Scalar> depth_m;  ///< backward needs whether or not the caller keeps its images

  void resize(int pixel_count) {
    final_transmittance.resize(pixel_count);
    last_entry.resize(pixel_count);
    alpha.resize(pixel_count);
    depth_m.resize(pixel_count);
  }
};

/// Which lane pack runs the float kernels: the baseline x86-64 one (4 lanes, SSE2) or the AVX2
/// one (8 lanes over 4 columns x 2 rows, rasterization_avx2.cpp). The double kernels always run
/// one lane.
enum class LanePath { kBaseline, kAvx2 };

/// True when this build has the AVX2 kernels and this CPU (and its OS) runs AVX2.
bool avx2_available();

/// Forward: composites tile `tile` into `out` (sized beforehand) and records the pixel state.
/// Returns the number of pixel-splat blends it composited.
template <typename Scalar>
long long rasterize_tile_forward(LanePath path, int tile, const std::vector<ProjectedSplat<Scalar>>& splats,
                                 const TileBins& bins, RenderImagesT<Scalar>& out, PixelState<Scalar>& state);

/// Backward: for every entry of tile `tile`, writes that splat's dL/d(2D quantities) over the
/// tile's pixels into slots[splat.slot_offset + (tile index within the splat's tile box)].
/// `grad` holds dL/d(rendered channels) (empty channel = 0).
template <typename Scalar>
void rasterize_tile_backward(LanePath path, int tile, const std::vector<ProjectedSplat<Scalar>>& splats,
                             const TileBins& bins, const PixelState<Scalar>& state, const RenderImagesT<Scalar>& grad,
                             std::vector<SplatGradient<Scalar>>& slots);

/// Fisher: for every entry of tile `tile`, writes sum over the tile's pixels of the squared
/// per-pixel gradient of expected depth w.r.t. the splat's world mean (plus color_weight times the
/// same for each rgb channel) into slots as above. mean_maps[splat] from mean_gradient_map.
template <typename Scalar>
void rasterize_tile_fisher(LanePath path, int tile, const std::vector<ProjectedSplat<Scalar>>& splats,
                           const TileBins& bins, const PixelState<Scalar>& state, int width, int height,
                           const std::vector<Eigen::Matrix<Scalar, 3, 6>>& mean_maps, Scalar color_weight,
                           std::vector<std::array<Scalar, 3>>& slots);

}  // namespace agdds::splat::detail
