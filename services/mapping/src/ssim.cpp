#include "agdds/mapping/ssim.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>

namespace agdds::mapping {

Ssim::Ssim(const SsimSettings& settings, int thread_count)
    : settings_(settings), pool_(thread_count >= 1 ? thread_count : throw std::invalid_argument(
                                                                      "Ssim: thread_count must be >= 1")) {
  if (settings.window_size_px < 1 || settings.window_size_px % 2 == 0)
    throw std::invalid_argument("Ssim: window_size_px must be odd and >= 1, got " +
                                std::to_string(settings.window_size_px));
  if (!(settings.sigma_px > 0.0) || !(settings.c1 > 0.0) || !(settings.c2 > 0.0))
    throw std::invalid_argument("Ssim: sigma_px, c1 and c2 must be > 0");
  const int half = settings.window_size_px / 2;
  window_.resize(static_cast<std::size_t>(settings.window_size_px));
  double sum = 0.0;
  for (int k = -half; k <= half; ++k) {
    const double w = std::exp(-0.5 * k * k / (settings.sigma_px * settings.sigma_px));
    window_[static_cast<std::size_t>(k + half)] = w;
    sum += w;
  }
  for (double& w : window_) w /= sum;
  float_.resize(static_cast<std::size_t>(thread_count));
  double_.resize(static_cast<std::size_t>(thread_count));
  for (Buffers<float>& b : float_) b.window.assign(window_.begin(), window_.end());
  for (Buffers<double>& b : double_) b.window = window_;
}

template <>
std::vector<Ssim::Buffers<float>>& Ssim::buffers<float>() {
  return float_;
}
template <>
std::vector<Ssim::Buffers<double>>& Ssim::buffers<double>() {
  return double_;
}

template <typename T>
void Ssim::blur(Buffers<T>& b, const T* in, T* out) {
  const int w = width_, h = height_, half = settings_.window_size_px / 2;
  const T* g = b.window.data() + half;  // g[k] for k in [-half, half]
  T* t = b.tmp.data();
  // Horizontal pass: the interior columns with the full window (tap-outer loops, which vectorise),
  // then the border columns with the window cut at the image edge (zero padding).
  const int c_lo = std::min(half, w), c_hi = std::max(c_lo, w - half);
  for (int r = 0; r < h; ++r) {
    const T* __restrict row = in + static_cast<std::ptrdiff_t>(r) * w;
    T* __restrict trow = t + static_cast<std::ptrdiff_t>(r) * w;
    for (int c = c_lo; c < c_hi; ++c) trow[c] = T(0);
    for (int k = -half; k <= half; ++k) {
      const T gk = g[k];
      const T* __restrict src = row + k;
      for (int c = c_lo; c < c_hi; ++c) trow[c] += gk * src[c];
    }
    for (int c = 0; c < w; ++c) {
      if (c == c_lo) c = c_hi;
      if (c >= w) break;
      const int k0 = c - half < 0 ? -c : -half;
      const int k1 = c + half >= w ? w - 1 - c : half;
      T s = 0;
      for (int k = k0; k <= k1; ++k) s += g[k] * row[c + k];
      trow[c] = s;
    }
  }
  for (int r = 0; r < h; ++r) {
    const int k0 = r - half < 0 ? -r : -half;
    const int k1 = r + half >= h ? h - 1 - r : half;
    T* __restrict orow = out + static_cast<std::ptrdiff_t>(r) * w;
    for (int c = 0; c < w; ++c) orow[c] = T(0);
    for (int k = k0; k <= k1; ++k) {
      const T gk = g[k];
      const T* __restrict trow = t + static_cast<std::ptrdiff_t>(r + k) * w;
      for (int c = 0; c < w; ++c) orow[c] += gk * trow[c];
    }
  }
}

template <typename Scalar>
double Ssim::compute(const Scalar* x, const float* y, int width, int height, int channels,
                     typename std::remove_cv<Scalar>::type* dssim_dx) {
  using T = Scalar;
  if (width < 1 || height < 1 || channels < 1)
    throw std::invalid_argument("Ssim::compute: width, height and channels must be >= 1, got " +
                                std::to_string(width) + " x " + std::to_string(height) + " x " +
                                std::to_string(channels));
  if (x == nullptr || y == nullptr) throw std::invalid_argument("Ssim::compute: null image");
  width_ = width;
  height_ = height;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  std::vector<Buffers<T>>& per_thread = buffers<T>();
  for (Buffers<T>& b : per_thread)
    for (auto* v : {&b.tmp, &b.x, &b.y, &b.xx, &b.yy, &b.xy, &b.mu_x, &b.mu_y, &b.p_xx, &b.p_yy, &b.p_xy}) v->resize(n);
  channel_sums_.assign(static_cast<std::size_t>(channels), 0.0);
  const T c1 = static_cast<T>(settings_.c1), c2 = static_cast<T>(settings_.c2);
  const T inv_count = static_cast<T>(1.0 / (static_cast<double>(n) * channels));
  // One task per channel, each on its thread's buffers; every result has one writer, and the
  // channel sums are added in channel order, so any thread count gives the same bits.
  pool_.parallel_for(channels, [&](int ch, int thread) {
    Buffers<T>& b = per_thread[static_cast<std::size_t>(thread)];
    for (std::size_t i = 0; i < n; ++i) {
      const T xv = x[i * channels + ch];
      const T yv = static_cast<T>(y[i * channels + ch]);
      b.x[i] = xv;
      b.y[i] = yv;
      b.xx[i] = xv * xv;
      b.yy[i] = yv * yv;
      b.xy[i] = xv * yv;
    }
    blur(b, b.x.data(), b.mu_x.data());
    blur(b, b.y.data(), b.mu_y.data());
    blur(b, b.xx.data(), b.p_xx.data());
    blur(b, b.yy.data(), b.p_yy.data());
    blur(b, b.xy.data(), b.p_xy.data());
    double channel_sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const T mx = b.mu_x[i], my = b.mu_y[i];
      const T a1 = T(2) * mx * my + c1;
      const T a2 = T(2) * (b.p_xy[i] - mx * my) + c2;
      const T b1 = mx * mx + my * my + c1;
      const T b2 = (b.p_xx[i] - mx * mx) + (b.p_yy[i] - my * my) + c2;
      const T s = a1 * a2 / (b1 * b2);
      channel_sum += static_cast<double>(s);
      if (dssim_dx != nullptr) {
        // Per-pixel partials of S(mu_x, E[x^2], E[xy]) (mu_y, E[y^2] do not depend on x), scaled
        // by 1/count; reuse the product buffers, which are not needed any more for this channel.
        b.xx[i] = inv_count * s * (T(2) * my / a1 - T(2) * mx / b1 - T(2) * my / a2 + T(2) * mx / b2);  // dS/dmu_x
        b.yy[i] = inv_count * (-s / b2);                                                                // dS/dE[x^2]
        b.xy[i] = inv_count * (T(2) * s / a2);                                                          // dS/dE[xy]
      }
    }
    channel_sums_[static_cast<std::size_t>(ch)] = channel_sum;
    if (dssim_dx != nullptr) {
      // The zero-padded symmetric window is a symmetric linear operator, so its transpose is itself.
      blur(b, b.xx.data(), b.mu_x.data());
      blur(b, b.yy.data(), b.p_xx.data());
      blur(b, b.xy.data(), b.p_xy.data());
      for (std::size_t i = 0; i < n; ++i)
        dssim_dx[i * channels + ch] = b.mu_x[i] + T(2) * b.x[i] * b.p_xx[i] + b.y[i] * b.p_xy[i];
    }
  });
  double ssim_sum = 0.0;
  for (double v : channel_sums_) ssim_sum += v;
  return ssim_sum / (static_cast<double>(n) * channels);
}

template double Ssim::compute<float>(const float*, const float*, int, int, int, float*);
template double Ssim::compute<double>(const double*, const float*, int, int, int, double*);

}  // namespace agdds::mapping
