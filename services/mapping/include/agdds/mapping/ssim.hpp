#pragma once
// Structural similarity (SSIM, Wang et al. 2004) of two images as used by the 3DGS training loss:
// Gaussian window (11 x 11, sigma 1.5 px, separable, zero padding at the border like a padded
// convolution), C1 = 0.01^2, C2 = 0.03^2 for values in [0, 1], mean over every pixel and channel.
// Also gives the exact gradient of that mean with respect to the first image, written by hand.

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
/// one image size do not allocate). Work is split over image rows (all channels of a row in one
/// task, in four passes: products + horizontal blur, vertical blur + SSIM map, and the same two for
/// the gradient), so two threads are busy all the time; every value has one writer and the row
/// sums are added in row order, so the result is bitwise the same for any thread count.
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

  /// The normalised 1D window (window_size_px taps, sums to 1).
  const std::vector<double>& window() const { return window_; }

 private:
  // Work images, channels interleaved like the input; one set shared by all threads (every task
  // writes its own rows).
  template <typename T>
  struct Buffers {
    std::vector<T> window;
    std::vector<T> x, y, xx, yy, xy;               // inputs and their products (later: partials)
    std::vector<T> h_x, h_y, h_xx, h_yy, h_xy;     // after the horizontal pass
    std::vector<T> mu_x, mu_y, p_xx, p_yy, p_xy;   // after both passes (local means)
  };
  template <typename T>
  Buffers<T>& buffers();
  // One row of the separable window with zero padding, on channel-interleaved rows.
  template <typename T>
  void blur_row_horizontal(const T* g, const T* in, T* out, int row) const;
  template <typename T>
  void blur_row_vertical(const T* g, const T* in, T* out, int row) const;

  SsimSettings settings_;
  std::vector<double> window_;
  int width_ = 0;
  int height_ = 0;
  int channels_ = 0;
  splat::ThreadPool pool_;
  Buffers<float> float_;
  Buffers<double> double_;
  std::vector<double> row_sums_;
};

}  // namespace agdds::mapping
