#include "rasterization.hpp"

#include <type_traits>

#include "lanes.hpp"
#include "rasterization_kernels.hpp"

namespace agdds::splat::detail {

namespace {

// Lane groups start at multiples of the lane columns, so a tile row holds whole groups.
static_assert(kTileSize % Lanes<float>::kCols == 0 && kTileSize % Lanes<double>::kCols == 0);
static_assert(sizeof(Eigen::Matrix<float, 3, 6>) == 18 * sizeof(float) &&
              sizeof(Eigen::Matrix<double, 3, 6>) == 18 * sizeof(double));
static_assert(sizeof(std::array<float, 3>) == 3 * sizeof(float) && sizeof(std::array<double, 3>) == 3 * sizeof(double));

template <typename Scalar>
TileJob<Scalar> job_of(const std::vector<ProjectedSplat<Scalar>>& splats, const TileBins& bins, int width, int height) {
  return {splats.data(), bins.entries.data(), bins.tile_offsets.data(), bins.tiles_x, width, height};
}

template <typename Scalar>
StateIn<Scalar> state_of(const PixelState<Scalar>& state) {
  return {state.final_transmittance.data(), state.alpha.data(), state.depth_m.data(), state.last_entry.data()};
}

template <typename Scalar>
const Scalar* data_or_null(const std::vector<Scalar>& v) {
  return v.empty() ? nullptr : v.data();
}

// Whether the float kernels may take the AVX2 path at all (the build has it and the CPU runs it).
#ifdef AGDDS_SPLAT_AVX2
constexpr bool kBuiltWithAvx2 = true;
#else
constexpr bool kBuiltWithAvx2 = false;
#endif

}  // namespace

bool avx2_available() {
  if constexpr (!kBuiltWithAvx2) return false;
#if defined(__x86_64__) || defined(__i386__)
  // GCC's check includes the OS saving the YMM registers (XGETBV).
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
#else
  return false;
#endif
}

template <typename Scalar>
long long rasterize_tile_forward(LanePath path, int tile, const std::vector<ProjectedSplat<Scalar>>& splats,
                                 const TileBins& bins, RenderImagesT<Scalar>& out, PixelState<Scalar>& state) {
  const TileJob<Scalar> job = job_of(splats, bins, out.width, out.height);
  const ForwardOut<Scalar> o{out.rgb.data(),
                             out.depth_m.data(),
                             out.alpha.data(),
                             out.target.data(),
                             state.final_transmittance.data(),
                             state.alpha.data(),
                             state.depth_m.data(),
                             state.last_entry.data()};
  if constexpr (std::is_same_v<Scalar, float> && kBuiltWithAvx2)
    if (path == LanePath::kAvx2) return tile_forward_avx2(tile, job, o);
  return tile_forward<Lanes<Scalar>>(tile, job, o);
}

template <typename Scalar>
void rasterize_tile_backward(LanePath path, int tile, const std::vector<ProjectedSplat<Scalar>>& splats,
                             const TileBins& bins, const PixelState<Scalar>& state, const RenderImagesT<Scalar>& grad,
                             std::vector<SplatGradient<Scalar>>& slots) {
  const TileJob<Scalar> job = job_of(splats, bins, grad.width, grad.height);
  const GradIn<Scalar> g{data_or_null(grad.rgb), data_or_null(grad.depth_m), data_or_null(grad.alpha),
                         data_or_null(grad.target)};
  if constexpr (std::is_same_v<Scalar, float> && kBuiltWithAvx2)
    if (path == LanePath::kAvx2) return tile_backward_avx2(tile, job, state_of(state), g, slots.data());
  tile_backward<Lanes<Scalar>>(tile, job, state_of(state), g, slots.data());
}

template <typename Scalar>
void rasterize_tile_fisher(LanePath path, int tile, const std::vector<ProjectedSplat<Scalar>>& splats,
                           const TileBins& bins, const PixelState<Scalar>& state, int width, int height,
                           const std::vector<Eigen::Matrix<Scalar, 3, 6>>& mean_maps, Scalar color_weight,
                           std::vector<std::array<Scalar, 3>>& slots) {
  const TileJob<Scalar> job = job_of(splats, bins, width, height);
  const Scalar* maps = mean_maps.empty() ? nullptr : mean_maps.front().data();
  Scalar* out = slots.empty() ? nullptr : slots.front().data();
  if constexpr (std::is_same_v<Scalar, float> && kBuiltWithAvx2)
    if (path == LanePath::kAvx2) return tile_fisher_avx2(tile, job, state_of(state), maps, color_weight, out);
  tile_fisher<Lanes<Scalar>>(tile, job, state_of(state), maps, color_weight, out);
}

#define AGDDS_INSTANTIATE(S)                                                                                     \
  template long long rasterize_tile_forward<S>(LanePath, int, const std::vector<ProjectedSplat<S>>&,           \
                                               const TileBins&, RenderImagesT<S>&, PixelState<S>&);             \
  template void rasterize_tile_backward<S>(LanePath, int, const std::vector<ProjectedSplat<S>>&, const TileBins&, \
                                           const PixelState<S>&, const RenderImagesT<S>&,                         \
                                           std::vector<SplatGradient<S>>&);                                       \
  template void rasterize_tile_fisher<S>(LanePath, int, const std::vector<ProjectedSplat<S>>&, const TileBins&,  \
                                         const PixelState<S>&, int, int,                                          \
                                         const std::vector<Eigen::Matrix<S, 3, 6>>&, S,                           \
                                         std::vector<std::array<S, 3>>&);
AGDDS_INSTANTIATE(float)
AGDDS_INSTANTIATE(double)
#undef AGDDS_INSTANTIATE

}  // namespace agdds::splat::detail
