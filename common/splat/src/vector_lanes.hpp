#pragma once
// A float lane pack on GCC/Clang vector extensions: kCount lanes covering kCols adjacent columns of
// kCount / kCols adjacent rows of a tile (lane k at column k % kCols, row k / kCols). Lanes<float>
// (lanes.hpp, 4 x 1, SSE2) and LanesAvx2 (lanes_avx2.hpp, 4 x 2) are this template; each is
// instantiated only in the file built for its instruction set (rasterization_kernels.hpp says
// why that matters). Every lane does the same operations in the same order on any pack, so a
// lane's value does not depend on the pack. Internal to agdds_splat.

#include <cstdint>
#include <cstring>

namespace agdds::splat::detail {

/// FloatV and IntV: vector types of Count floats and Count int32 (GCC does not take a vector_size
/// that depends on a template parameter, so the packs name theirs).
template <typename FloatV, typename IntV, int Count, int Cols>
struct VectorLanes {
  using Scalar = float;
  static constexpr int kCount = Count, kCols = Cols, kRows = Count / Cols;
  static_assert(Count % Cols == 0 && sizeof(FloatV) == Count * sizeof(float) && sizeof(IntV) == Count * sizeof(int32_t));
  using V = FloatV;
  using M = IntV;  ///< masks are -1 / 0; also counters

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
  static M lane_col() {
    M m;
    for (int k = 0; k < kCount; ++k) m[k] = k % kCols;
    return m;
  }
  static M lane_row() {
    M m;
    for (int k = 0; k < kCount; ++k) m[k] = k / kCols;
    return m;
  }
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

}  // namespace agdds::splat::detail
