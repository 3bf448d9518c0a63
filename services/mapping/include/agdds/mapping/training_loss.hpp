#pragma once
// The reference training loss of method.md section 1 and its exact gradient with respect to the
// rendered images:
//   L = 0.8 L1(rgb) + 0.2 (1 - SSIM(rgb)) + 1.0 L1(depth on valid pixels) + 0.1 BCE(target, mask)
// L1(rgb) is the mean over all pixels and channels, L1(depth) the mean over the pixels with an
// observed depth return (zero when there is none), BCE the mean over all pixels of
// -(m log p + (1 - m) log(1 - p)) with the rendered target probability p clamped to
// [1e-6, 1 - 1e-6] (zero gradient where the clamp is active). SSIM: see ssim.hpp.

#include "agdds/mapping/ssim.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "agdds/mapping/training_frame.hpp"
#include "agdds/splat/render_images.hpp"

namespace agdds::mapping {

/// Weights of the four terms (the defaults are the reference setting). Each must be finite, >= 0.
struct LossWeights {
  double rgb_l1 = 0.8;
  double rgb_dssim = 0.2;  ///< weight of (1 - SSIM)
  double depth_l1 = 1.0;
  double target_bce = 0.1;
};

/// The loss value and its unweighted terms.
struct LossTerms {
  double total = 0.0;            ///< the weighted sum, what the gradient is of
  double rgb_l1 = 0.0;           ///< mean |rendered - observed| over pixels and channels
  double ssim = 0.0;             ///< mean SSIM (1 = identical); the loss term is 1 - ssim
  double depth_l1_m = 0.0;       ///< mean |rendered - observed| depth over valid pixels, metres
  double target_bce = 0.0;       ///< mean binary cross-entropy, nats
  int valid_depth_pixels = 0;    ///< pixels with an observed depth return
};

/// Holds the SSIM workspace, so repeated calls at one image size do not allocate. Not thread-safe.
class TrainingLoss {
 public:
  /// Precondition (throws std::invalid_argument): weights finite and >= 0, ssim settings valid,
  /// thread_count >= 1 (the SSIM's and the per-pixel terms' threads, a block of rows each; same
  /// bits for any count).
  explicit TrainingLoss(const LossWeights& weights = {}, const SsimSettings& ssim = {}, int thread_count = 1);

  /// Evaluates L for `rendered` (rgb, depth_m and target channels of a SplatRenderer render; alpha
  /// is not used) against `observed`, and overwrites `dL_drendered` with dL/d(rgb, depth_m, target)
  /// in the layout SplatRenderer::backward takes (its alpha channel is left empty = zero gradient).
  /// Preconditions (throw std::invalid_argument): observed.validate() is empty; rendered has the
  /// observed camera's size, full rgb/depth_m/target channels, all finite.
  template <typename Scalar>
  LossTerms evaluate(const splat::RenderImagesT<Scalar>& rendered, const TrainingFrame& observed,
                     splat::RenderImagesT<Scalar>& dL_drendered);

  const LossWeights& weights() const { return weights_; }

 private:
  LossWeights weights_;
  Ssim ssim_;
  splat::ThreadPool pool_;  ///< the per-pixel terms, a block of rows per thread
  struct RowSums {
    double rgb_l1 = 0, depth_l1 = 0, bce = 0;
    int valid = 0;
  };
  std::vector<RowSums> row_sums_;
  std::vector<float> dssim_float_;
  std::vector<double> dssim_double_;
  template <typename Scalar>
  std::vector<Scalar>& dssim();
};

}  // namespace agdds::mapping
