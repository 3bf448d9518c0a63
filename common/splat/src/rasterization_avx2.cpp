// The tile kernels on 8 AVX2 lanes. This file alone is built with -mavx2 (common/splat/
// CMakeLists.txt); rasterization.cpp calls it only when the CPU has AVX2 (lane_path()).
#ifdef AGDDS_SPLAT_AVX2
#include "lanes_avx2.hpp"
#include "rasterization_kernels.hpp"

namespace agdds::splat::detail {

long long tile_forward_avx2(int tile, const TileJob<float>& job, const ForwardOut<float>& out) {
  return tile_forward<LanesAvx2>(tile, job, out);
}

void tile_backward_avx2(int tile, const TileJob<float>& job, const StateIn<float>& state, const GradIn<float>& grad,
                        SplatGradient<float>* slots) {
  tile_backward<LanesAvx2>(tile, job, state, grad, slots);
}

void tile_fisher_avx2(int tile, const TileJob<float>& job, const StateIn<float>& state, const float* mean_maps,
                      float color_weight, float* slots) {
  tile_fisher<LanesAvx2>(tile, job, state, mean_maps, color_weight, slots);
}

}  // namespace agdds::splat::detail
#endif
