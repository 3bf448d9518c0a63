#pragma once
// The 8-lane float pack of the AVX2 kernels: 4 columns x 2 rows of a tile, so a splat's typical
// 4-row, 3-pixel-wide footprint in a tile takes about half the groups of the 4-lane pack.
// Included only by rasterization_avx2.cpp (built with -mavx2 -mno-fma, so a lane computes the
// same bits as on Lanes<float>). Internal to agdds_splat.

#include <cstdint>

#include "vector_lanes.hpp"

namespace agdds::splat::detail {
namespace {

typedef float Float8 __attribute__((vector_size(8 * sizeof(float))));
typedef int32_t Int8 __attribute__((vector_size(8 * sizeof(int32_t))));
struct LanesAvx2 : VectorLanes<Float8, Int8, 8, 4> {};

}  // namespace
}  // namespace agdds::splat::detail
