#pragma once
// Structural similarity (SSIM, Wang et al. 2004) of two images as used by the 3DGS training loss:
// Gaussian window (11 x 11, sigma 1.5 px, separable, zero padding at the border like a padded
// convolution), C1 = 0.01^2, C2 = 0.03^2 for values in [0, 1], mean over every pixel and channel.
// Also gives the exact gradient of that mean with respect to the first image, written by hand.

#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <vector>

#include "agdds/splat/thread_pool.hpp"

namespace agdds::mapping {

struct SsimSettings {
  int window_size_px = 11;  ///< odd, >= 1
  double sigma_px = 1.5;    ///< > 0
  double c1 = 0.01 * 0.01;  ///< > 0
  double c2 = 0.03 * 0.03;  ///< > 0
};

/// Holds the window, a thread pool and work buffers (they keep their capacity, so repeated calls at
/// one image size do not allocate). Work is split over image rows, one contiguous block of rows per
/// thread (all channels of a row together, in four passes: products + horizontal blur, vertical
/// blur + SSIM map, and the same two for the gradient); every value has one writer and the row
/// sums are added in row order, so the result is bitwise the same for any thread count.
/// The local means of the observed image y (mu_y, E[y^2]) do not change between training steps,
/// so they are kept for the last kObservedCached observed images (keyed by address and size, and
/// used only while y's values are still those they were made from: a changed image is redone).
/// That saves 4 of the 16 blur passes of a step; the result is bitwise the same as without it.
/// Not thread-safe.
class Ssim {
 public:
  /// Preconditions (throw std::invalid_argument): settings as documented on SsimSettings,
  /// thread_count >= 1 (the calling thread is one of them).
  explicit Ssim(const SsimSettings& settings = {}, int thread_count = 1);

  /// Mean SSIM of x against y, both width x height with `channels` interleaved values per pixel
  /// (pixel (col, row), channel c at index (row * width + col) * channels + c). When dssim_dx is
  /// not null it receives d(mean SSIM)/dx, same layout (width * height * channels values).
  /// Preconditions (throw std::invalid_argument): width, height, channels >= 1; x and y non-null.
  /// Scalar is float or double and is also the type of the arithmetic (float for speed in
  /// training, double for finite-difference tests); the mean is accumulated in double.
  /// (dssim_dx is a non-deduced parameter, so a literal nullptr works.)
  template <typename Scalar>
  double compute(const Scalar* x, const float* y, int width, int height, int channels,
                 typename std::remove_cv<Scalar>::type* dssim_dx);

  /// Observed images whose local means are kept (a trainer cycles through an episode's views).
  static constexpr std::size_t kObservedCached = 8;
  /// Calls that found y's local means kept (for tests and benchmarks).
  std::size_t observed_cache_hits() const { return cache_hits_; }

  /// The normalised 1D window (window_size_px taps, sums to 1).
  const std::vector<double>& window() const { return window_; }

 private:
  // Work images, channels interleaved like the input; one set shared by all threads (every task
  // writes its own rows).
  // An observed image's values and local means.
  template <typename T>
  struct Observed {
    const float* key = nullptr;
    int width = 0, height = 0, channels = 0;
    std::uint64_t last_used = 0;
    std::vector<T> y, mu_y, p_yy;
  };
  template <typename T>
  struct Buffers {
    std::vector<T> window;
    std::vector<T> x, yy, xx, xy;                  // inputs and their products (later: partials)
    std::vector<T> h_x, h_y, h_xx, h_yy, h_xy;     // after the horizontal pass
    std::vector<T> mu_x, p_xx, p_xy;               // after both passes (local means)
    std::vector<Observed<T>> observed;             // at most kObservedCached
  };
  // The kept local means of y, made (in place of the least recently used) when not kept.
  template <typename T>
  const Observed<T>& observed(const float* y, std::size_t total);
  template <typename T>
  Buffers<T>& buffers();
  // One row of the separable window with zero padding, on channel-interleaved rows.
  template <typename T>
  void blur_row_horizontal(const T* g, const T* in, T* out, int row) const;
  template <typename T>
  void blur_row_vertical(const T* g, const T* in, T* out, int row) const;

  // f(row) for every row, one contiguous block of rows per thread (each pass's vertical blur then
  // reads rows its own core wrote, but for the few at a block's edge).
  template <typename F>
  void for_rows(int height, F&& f) {
    pool_.parallel_for_blocks(height, [&](int begin, int end) {
      for (int r = begin; r < end; ++r) f(r);
    });
  }

  SsimSettings settings_;
  std::vector<double> window_;
  int width_ = 0;
  int height_ = 0;
  int channels_ = 0;
  splat::ThreadPool pool_;
  Buffers<float> float_;
  Buffers<double> double_;
  std::vector<double> row_sums_;
  std::uint64_t calls_ = 0;
  std::size_t cache_hits_ = 0;
};

}  // namespace agdds::mapping
