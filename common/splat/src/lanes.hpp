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

namespace agdds::splat::detail {

template <typename Scalar>
struct Lanes;

template <>
struct Lanes<float> {
  // Four lanes match SSE2, the baseline x86-64 target, and the ~6-pixel row segments of typical
  // splats in a 16-pixel tile row (wider groups waste more masked lanes).
  using Scalar = float;
  static constexpr int kCount = 4, kCols = 4, kRows = 1;
  typedef float V __attribute__((vector_size(kCount * sizeof(float))));
  typedef int32_t M __attribute__((vector_size(kCount * sizeof(int32_t))));  ///< masks are -1 / 0; also counters

  static V broadcast(float x) { return V{} + x; }
  static M broadcast_int(int x) { return M{} + x; }
  static V load(const float* p) {
    V v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static M load(const int* p) {
    M v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
  static void store(float* p, V v) { std::memcpy(p, &v, sizeof v); }
  static void store(int* p, M v) { std::memcpy(p, &v, sizeof v); }
  static M lane_col() { return M{0, 1, 2, 3}; }
  static M lane_row() { return M{}; }
  static V to_scalar(M m) { return __builtin_convertvector(m, V); }
  /// 1 where the mask is set, 0 elsewhere (to count lanes).
  static M ones(M m) { return m & 1; }
  /// True when any lane of the mask is set.
  static bool any(M m) {
    uint64_t words[sizeof(M) / 8];
    std::memcpy(words, &m, sizeof m);
    uint64_t acc = 0;
    for (uint64_t w : words) acc |= w;
    return acc != 0;
  }
  static float sum(V v) {
    float s = 0;
    for (int k = 0; k < kCount; ++k) s += v[k];
    return s;
  }
  static int sum(M v) {
    int s = 0;
    for (int k = 0; k < kCount; ++k) s += v[k];
    return s;
  }
  /// exp(-s) for 0 <= s <= 80: a Cephes-style polynomial (about 1 ulp), branch-free.
  static V exp_neg(V s) {
    const V x = -s;
    // Round x / ln 2 to the nearest integer with the 1.5 * 2^23 trick.
    const V n = (x * 1.44269504088896341f + 12582912.f) - 12582912.f;
    const V r = x - n * 0.693359375f + n * 2.12194440e-4f;  // x - n ln 2 in two parts
    // exp(r) = 1 + r + r^2 P(r) with Cephes' P, evaluated in Estrin form (shorter dependency chain).
    const V r2 = r * r;
    const V q01 = 5.0000001201e-1f + 1.6666665459e-1f * r;
    const V q23 = 4.1665795894e-2f + 8.3334519073e-3f * r;
    const V q45 = 1.3981999507e-3f + 1.9875691500e-4f * r;
    const V P = q01 + r2 * (q23 + r2 * q45);
    const V p = (1.f + r) + r2 * P;
    const M bits = (__builtin_convertvector(n, M) + 127) << 23;
    V scale;
    std::memcpy(&scale, &bits, sizeof scale);
    return p * scale;
  }
};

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
