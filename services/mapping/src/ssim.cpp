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
  float_.window.assign(window_.begin(), window_.end());
  double_.window = window_;
}

template <>
Ssim::Buffers<float>& Ssim::buffers<float>() {
  return float_;
}
template <>
Ssim::Buffers<double>& Ssim::buffers<double>() {
  return double_;
}

// Rows hold width x channels values; tap k of channel c at column col reads column col + k.
// Interior columns use the full window with tap-outer loops (they vectorise); the border columns
// cut the window at the image edge (zero padding). Taps are added in the same order everywhere.
template <typename T>
void Ssim::blur_row_horizontal(const T* g, const T* in, T* out, int r) const {
  const int w = width_, ch = channels_, half = settings_.window_size_px / 2;
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(w) * ch;
  const T* __restrict row = in + r * stride;
  T* __restrict orow = out + r * stride;
  const int c_lo = std::min(half, w), c_hi = std::max(c_lo, w - half);
  const std::ptrdiff_t i_lo = static_cast<std::ptrdiff_t>(c_lo) * ch, i_hi = static_cast<std::ptrdiff_t>(c_hi) * ch;
  for (std::ptrdiff_t i = i_lo; i < i_hi; ++i) orow[i] = T(0);
  for (int k = -half; k <= half; ++k) {
    const T gk = g[k];
    const T* __restrict src = row + static_cast<std::ptrdiff_t>(k) * ch;
    for (std::ptrdiff_t i = i_lo; i < i_hi; ++i) orow[i] += gk * src[i];
  }
  for (int c = 0; c < w; ++c) {
    if (c == c_lo) c = c_hi;
    if (c >= w) break;
    const int k0 = c - half < 0 ? -c : -half;
    const int k1 = c + half >= w ? w - 1 - c : half;
    for (int q = 0; q < ch; ++q) {
      T s = 0;
      for (int k = k0; k <= k1; ++k) s += g[k] * row[static_cast<std::ptrdiff_t>(c + k) * ch + q];
      orow[static_cast<std::ptrdiff_t>(c) * ch + q] = s;
    }
  }
}

template <typename T>
void Ssim::blur_row_vertical(const T* g, const T* in, T* out, int r) const {
  const int h = height_, half = settings_.window_size_px / 2;
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(width_) * channels_;
  const int k0 = r - half < 0 ? -r : -half;
  const int k1 = r + half >= h ? h - 1 - r : half;
  T* __restrict orow = out + r * stride;
  for (std::ptrdiff_t i = 0; i < stride; ++i) orow[i] = T(0);
  for (int k = k0; k <= k1; ++k) {
    const T gk = g[k];
    const T* __restrict trow = in + (r + k) * stride;
    for (std::ptrdiff_t i = 0; i < stride; ++i) orow[i] += gk * trow[i];
  }
}

template <typename T>
const Ssim::Observed<T>& Ssim::observed(const float* y, std::size_t total) {
  Buffers<T>& b = buffers<T>();
  ++calls_;
  Observed<T>* o = nullptr;
  for (Observed<T>& e : b.observed)
    if (e.key == y && e.width == width_ && e.height == height_ && e.channels == channels_) o = &e;
  if (o != nullptr) {
    bool same = true;  // the caller may have refilled the same buffer with a new image
    for (std::size_t i = 0; i < total && same; ++i) same = o->y[i] == static_cast<T>(y[i]);
    if (same) {
      o->last_used = calls_;
      ++cache_hits_;
      return *o;
    }
  } else if (b.observed.size() < kObservedCached) {
    o = &b.observed.emplace_back();
  } else {  // the least recently used
    o = &b.observed.front();
    for (Observed<T>& e : b.observed)
      if (e.last_used < o->last_used) o = &e;
  }
  o->key = y;
  o->width = width_;
  o->height = height_;
  o->channels = channels_;
  o->last_used = calls_;
  o->y.resize(total);
  o->mu_y.resize(total);
  o->p_yy.resize(total);
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(width_) * channels_;
  const T* g = b.window.data() + settings_.window_size_px / 2;
  for_rows(height_, [&](int r) {
    const std::ptrdiff_t begin = r * stride;
    for (std::ptrdiff_t i = begin; i < begin + stride; ++i) {
      const T yv = static_cast<T>(y[i]);
      o->y[i] = yv;
      b.yy[i] = yv * yv;
    }
    blur_row_horizontal(g, o->y.data(), b.h_y.data(), r);
    blur_row_horizontal(g, b.yy.data(), b.h_yy.data(), r);
  });
  for_rows(height_, [&](int r) {
    blur_row_vertical(g, b.h_y.data(), o->mu_y.data(), r);
    blur_row_vertical(g, b.h_yy.data(), o->p_yy.data(), r);
  });
  return *o;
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
  channels_ = channels;
  const std::ptrdiff_t stride = static_cast<std::ptrdiff_t>(width) * channels;
  const std::size_t total = static_cast<std::size_t>(stride) * static_cast<std::size_t>(height);
  Buffers<T>& b = buffers<T>();
  for (auto* v : {&b.x, &b.xx, &b.yy, &b.xy, &b.h_x, &b.h_y, &b.h_xx, &b.h_yy, &b.h_xy, &b.mu_x, &b.p_xx, &b.p_xy})
    v->resize(total);
  const Observed<T>& obs = observed<T>(y, total);
  row_sums_.assign(static_cast<std::size_t>(height), 0.0);
  const T* g = b.window.data() + settings_.window_size_px / 2;  // g[k] for k in [-half, half]
  const T c1 = static_cast<T>(settings_.c1), c2 = static_cast<T>(settings_.c2);
  const T inv_count = static_cast<T>(1.0 / static_cast<double>(total));

  // Pass 1: products of each row, then their horizontal blur (y's own are kept in `obs`).
  for_rows(height, [&](int r) {
    const std::ptrdiff_t o = r * stride;
    for (std::ptrdiff_t i = o; i < o + stride; ++i) {
      const T xv = x[i];
      b.x[i] = xv;
      b.xx[i] = xv * xv;
      b.xy[i] = xv * obs.y[i];
    }
    blur_row_horizontal(g, b.x.data(), b.h_x.data(), r);
    blur_row_horizontal(g, b.xx.data(), b.h_xx.data(), r);
    blur_row_horizontal(g, b.xy.data(), b.h_xy.data(), r);
  });
  // Pass 2: vertical blur of each row, the SSIM map there and its per-pixel partials.
  for_rows(height, [&](int r) {
    blur_row_vertical(g, b.h_x.data(), b.mu_x.data(), r);
    blur_row_vertical(g, b.h_xx.data(), b.p_xx.data(), r);
    blur_row_vertical(g, b.h_xy.data(), b.p_xy.data(), r);
    double row_sum = 0.0;
    const std::ptrdiff_t o = r * stride;
    for (std::ptrdiff_t i = o; i < o + stride; ++i) {
      const T mx = b.mu_x[i], my = obs.mu_y[i];
      const T a1 = T(2) * mx * my + c1;
      const T a2 = T(2) * (b.p_xy[i] - mx * my) + c2;
      const T b1 = mx * mx + my * my + c1;
      const T b2 = (b.p_xx[i] - mx * mx) + (obs.p_yy[i] - my * my) + c2;
      const T s = a1 * a2 / (b1 * b2);
      row_sum += static_cast<double>(s);
      if (dssim_dx != nullptr) {
        // Partials of S(mu_x, E[x^2], E[xy]) (mu_y, E[y^2] do not depend on x), scaled by
        // 1/count, into the product buffers: pass 1 is done with them.
        b.xx[i] = inv_count * s * (T(2) * my / a1 - T(2) * mx / b1 - T(2) * my / a2 + T(2) * mx / b2);  // dS/dmu_x
        b.yy[i] = inv_count * (-s / b2);                                                                // dS/dE[x^2]
        b.xy[i] = inv_count * (T(2) * s / a2);                                                          // dS/dE[xy]
      }
    }
    row_sums_[static_cast<std::size_t>(r)] = row_sum;
  });
  if (dssim_dx != nullptr) {
    // The zero-padded symmetric window is a symmetric linear operator, so its transpose is
    // itself: blur the partials back (horizontal buffers reused), then combine per pixel.
    for_rows(height, [&](int r) {
      blur_row_horizontal(g, b.xx.data(), b.h_xx.data(), r);
      blur_row_horizontal(g, b.yy.data(), b.h_yy.data(), r);
      blur_row_horizontal(g, b.xy.data(), b.h_xy.data(), r);
    });
    for_rows(height, [&](int r) {
      blur_row_vertical(g, b.h_xx.data(), b.mu_x.data(), r);
      blur_row_vertical(g, b.h_yy.data(), b.p_xx.data(), r);
      blur_row_vertical(g, b.h_xy.data(), b.p_xy.data(), r);
      const std::ptrdiff_t o = r * stride;
      for (std::ptrdiff_t i = o; i < o + stride; ++i)
        dssim_dx[i] = b.mu_x[i] + T(2) * b.x[i] * b.p_xx[i] + obs.y[i] * b.p_xy[i];
    });
  }
  double ssim_sum = 0.0;
  for (double v : row_sums_) ssim_sum += v;
  return ssim_sum / static_cast<double>(total);
}

template double Ssim::compute<float>(const float*, const float*, int, int, int, float*);
template double Ssim::compute<double>(const double*, const float*, int, int, int, double*);

}  // namespace agdds::mapping
