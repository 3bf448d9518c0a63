#pragma once
// The CPU Gaussian splatting renderer: forward render of one camera, the exact backward of that
// render, and the Fisher diagonal over means of a candidate view. Tile-based (16x16 pixels) and
// multithreaded over tiles; all buffers live in the renderer and are reused, so after the first
// call at a given size a render/backward step does not allocate.

#include <memory>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/splat/fisher_diagonal.hpp"
#include "agdds/splat/gaussian_map.hpp"
#include "agdds/splat/render_images.hpp"
#include "agdds/splat/thread_pool.hpp"

namespace agdds::splat {

/// The lane pack of the float kernels. kBest takes 8 AVX2 lanes where the CPU has AVX2 (4 columns
/// x 2 rows of a tile) and the baseline 4 SSE2 lanes elsewhere, or everywhere when the environment
/// sets AGDDS_SPLAT_LANES=baseline. A render is the same bits either way; gradients and Fisher
/// sums differ in float rounding only (their lanes add in another order): docs/splatting.md.
enum class SimdLanes { kBest, kBaseline };

struct RenderSettings {
  int thread_count = 2;  ///< threads used for every stage (the caller's thread counts as one)
  SimdLanes lanes = SimdLanes::kBest;
};

/// Not thread-safe: one renderer serves one caller at a time (give each thread its own).
/// Scalar is float for production; double exists for finite-difference tests.
template <typename Scalar>
class SplatRendererT {
 public:
  /// Precondition: settings.thread_count >= 1 (throws std::invalid_argument).
  explicit SplatRendererT(const RenderSettings& settings = {});
  ~SplatRendererT();
  SplatRendererT(const SplatRendererT&) = delete;
  SplatRendererT& operator=(const SplatRendererT&) = delete;

  /// Renders `map` seen from `camera` placed at world_T_camera (OpenCV optical frame) into `out`
  /// (resized to the camera). Remembers what backward() needs.
  /// Preconditions (throw std::invalid_argument): camera.validate() is empty, map.validate() is empty.
  void render(const GaussianMapT<Scalar>& map, const camera::PinholeCamera& camera,
              const geometry::Pose& world_T_camera, RenderImagesT<Scalar>& out);

  /// Exact gradient of a loss L through the last render(): given dL/d(rendered channels) in
  /// `dL_dimages` (same size as that render; an empty channel means zero), overwrites `grad` with
  /// dL/d(every parameter of map), shape of map; Gaussians that were not visible get zero.
  /// Preconditions: render() was called last with this same, unmodified map (size is checked).
  void backward(const GaussianMapT<Scalar>& map, const RenderImagesT<Scalar>& dL_dimages,
                GaussianGradientT<Scalar>& grad);

  /// The view's Fisher diagonal over means, H_v,i = sum over pixels p of (d D_p / d mu_i)^2 with D
  /// the rendered expected depth (plus settings.color_weight times the same for each rgb channel).
  /// Needs no image, so it works for a candidate view never captured. Overwrites `out` (size of map)
  /// and the state kept for backward().
  void fisher_means(const GaussianMapT<Scalar>& map, const camera::PinholeCamera& camera,
                    const geometry::Pose& world_T_camera, const FisherSettings& settings, FisherDiagonal& out);

  int thread_count() const { return pool_.thread_count(); }

  /// "avx2" or "baseline": the lane pack this renderer's float kernels run on (double: "baseline").
  const char* lane_path() const;

  /// Pixel-Gaussian pairs composited by the last render (blends; a speed measure).
  long long last_blend_count() const;

 private:
  struct Workspace;
  std::unique_ptr<Workspace> ws_;
  ThreadPool pool_;
};

using SplatRenderer = SplatRendererT<float>;

extern template class SplatRendererT<float>;
extern template class SplatRendererT<double>;

}  // namespace agdds::splat
