#pragma once
// The splat types shared by the pipeline's stages (projection.hpp, tile_binning.hpp,
// rasterization_kernels.hpp): plain structs and constants, no Eigen, so the AVX2 kernels'
// translation unit can include them (rasterization_kernels.hpp says why). Internal to agdds_splat.

namespace agdds::splat::detail {

/// Added to the 2D covariance (px^2) so every splat covers at least about a pixel (anti-aliasing).
inline constexpr double kBlurPx2 = 0.3;
/// Splats contribute only where alpha >= 1/255.
inline constexpr double kMinAlpha = 1.0 / 255.0;
inline constexpr double kMaxAlpha = 0.99;
/// A pixel stops compositing once its transmittance drops below this.
inline constexpr double kMinTransmittance = 1e-4;
/// The x/z and y/z clamp of the perspective Jacobian, as a multiple of tan(fov / 2) (as gsplat).
inline constexpr double kFovClampFactor = 1.3;
inline constexpr int kTileSize = 16;

/// One Gaussian as seen by one camera. Only valid when `visible`.
template <typename Scalar>
struct ProjectedSplat {
  Scalar mean_x, mean_y;              ///< continuous pixel coordinates of the projected centre
  Scalar conic_a, conic_b, conic_c;   ///< inverse 2D covariance [[a, b], [b, c]]
  Scalar opacity;                     ///< sigmoid(opacity logit)
  Scalar max_sigma;                   ///< ln(255 opacity): beyond this Mahalanobis term alpha < 1/255
  Scalar rgb[3];                      ///< activated colour
  Scalar depth_m;                     ///< camera-frame z
  Scalar target;                      ///< sigmoid(target logit)
  int x0, x1, y0, y1;                 ///< pixel box [x0, x1) x [y0, y1) where alpha can reach 1/255
  int tx0, tx1, ty0, ty1;             ///< tile box, same convention
  int slot_offset;                    ///< first of its (tile count) slots in per-intersection buffers
  bool visible;
};

/// dL/d(one splat's 2D quantities), accumulated over the pixels it touches.
template <typename Scalar>
struct SplatGradient {
  Scalar mean_x, mean_y, conic_a, conic_b, conic_c, opacity, rgb[3], depth_m, target;
  void set_zero() { mean_x = mean_y = conic_a = conic_b = conic_c = opacity = rgb[0] = rgb[1] = rgb[2] = depth_m = target = 0; }
  void add(const SplatGradient& o) {
    mean_x += o.mean_x; mean_y += o.mean_y; conic_a += o.conic_a; conic_b += o.conic_b; conic_c += o.conic_c;
    opacity += o.opacity; rgb[0] += o.rgb[0]; rgb[1] += o.rgb[1]; rgb[2] += o.rgb[2]; depth_m += o.depth_m;
    target += o.target;
  }
};

}  // namespace agdds::splat::detail
