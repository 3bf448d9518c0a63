#pragma once
// The rendered channels of one view, and (with the same layout) dL/d(those channels).

#include <cstddef>
#include <vector>

namespace agdds::splat {

/// Row-major images of width x height; pixel (col, row) is index row * width + col.
/// As a gradient, an empty channel means "dL/d(channel) = 0" (nothing is read from it).
template <typename Scalar>
struct RenderImagesT {
  int width = 0;
  int height = 0;
  std::vector<Scalar> rgb;      ///< 3 interleaved values per pixel (r, g, b), no background
  std::vector<Scalar> depth_m;  ///< expected depth sum z a T / sum a T along the optical axis; 0 where alpha ~ 0
  std::vector<Scalar> alpha;    ///< accumulated opacity sum a T = 1 - final transmittance
  std::vector<Scalar> target;   ///< composited target probability sum p a T

  int pixel_count() const { return width * height; }

  /// Sets the size and zero-fills all four channels (keeps capacity, so reuse does not allocate).
  void resize_zero(int w, int h) {
    width = w;
    height = h;
    const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    rgb.assign(3 * n, Scalar(0));
    depth_m.assign(n, Scalar(0));
    alpha.assign(n, Scalar(0));
    target.assign(n, Scalar(0));
  }
};

using RenderImages = RenderImagesT<float>;

}  // namespace agdds::splat
