#pragma once
// Fixed-width lane packs for the compositing loops (rasterization_kernels.hpp): float runs on
// GCC/Clang vector extensions (4 lanes of one tile row, SSE2: the baseline x86-64 target), double
// runs one lane (the reference used by the tests). The 8-lane AVX2 pack is lanes_avx2.hpp. The
// kernels are written once against this interface, so every pack shares the same maths: a pack
// covers kCols adjacent columns of kRows adjacent rows, lane k at column k % kCols, row k / kCols.
// Internal to agdds_splat.

#include <cmath>
#include <cstdint>
#include <cstring>

#include "vector_lanes.hpp"

namespace agdds::splat::detail {

template <typename Scalar>
struct Lanes;

// Four lanes match SSE2, the baseline x86-64 target, and the ~3-pixel row segments of typical
// splats in a 16-pixel tile row (wider groups of one row waste more masked lanes).
typedef float Float4 __attribute__((vector_size(4 * sizeof(float))));
typedef int32_t Int4 __attribute__((vector_size(4 * sizeof(int32_t))));
template <>
struct Lanes<float> : VectorLanes<Float4, Int4, 4, 4> {};

template <>
struct Lanes<double> {
  using Scalar = double;
  static constexpr int kCount = 1, kCols = 1, kRows = 1;
  using V = double;
  using M = int;  ///< 1 / 0

  static V broadcast(double x) { return x; }
  static M broadcast_int(int x) { return x; }
  static V load(const double* p) { return *p; }
  static M load(const int* p) { return *p; }
  static void store(double* p, V v) { *p = v; }
  static void store(int* p, M v) { *p = v; }
  static M lane_col() { return 0; }
  static M lane_row() { return 0; }
  static V to_scalar(M m) { return static_cast<double>(m); }
  static M ones(M m) { return m != 0; }
  static bool any(M m) { return m != 0; }
  static double sum(V v) { return v; }
  static int sum(M v) { return v; }
  static V exp_neg(V s) { return std::exp(-s); }
};

}  // namespace agdds::splat::detail
