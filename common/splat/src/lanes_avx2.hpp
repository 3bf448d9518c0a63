#pragma once
// The 8-lane float pack of the AVX2 kernels: 4 columns x 2 rows of a tile, so a splat's typical
// 4-row, 3-pixel-wide footprint in a tile takes about half the groups of the 4-lane pack. The
// same interface and the same per-lane arithmetic as Lanes<float> (lanes.hpp): no FMA, so a lane
// computes the same bits on either pack. Included only by rasterization_avx2.cpp (built with
// -mavx2); internal linkage, see rasterization_kernels.hpp. Internal to agdds_splat.

#include <cstdint>
#include <cstring>

namespace agdds::splat::detail {
namespace {

struct LanesAvx2 {
  using Scalar = float;
  static constexpr int kCount = 8, kCols = 4, kRows = 2;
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
  static M lane_col() { return M{0, 1, 2, 3, 0, 1, 2, 3}; }
  static M lane_row() { return M{0, 0, 0, 0, 1, 1, 1, 1}; }
  static V to_scalar(M m) { return __builtin_convertvector(m, V); }
  static M ones(M m) { return m & 1; }
  static bool any(M m) {
    uint64_t words[sizeof(M) / 8];
    std::memcpy(words, &m, sizeof m);
    return (words[0] | words[1] | words[2] | words[3]) != 0;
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
  /// exp(-s) for 0 <= s <= 80: Lanes<float>::exp_neg on 8 lanes (same operations, same bits).
  static V exp_neg(V s) {
    const V x = -s;
    const V n = (x * 1.44269504088896341f + 12582912.f) - 12582912.f;
    const V r = x - n * 0.693359375f + n * 2.12194440e-4f;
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

}  // namespace
}  // namespace agdds::splat::detail
