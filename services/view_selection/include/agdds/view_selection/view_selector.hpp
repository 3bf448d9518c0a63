#pragma once
// The view selection algorithm (the method's view score, see docs/view_selection.md): sample
// candidate cameras around the target, keep those the caller's reachability check accepts, score
// each with the requested method and return the best. No DDS: the service adapter turns a
// ViewSelectRequest and the latest map, H_D and entropy gradient into a SelectionInput.
//
// Methods:
//   activegrasp  I(v) = 1/2 sum_k J_k^2 [1/(H_D,k + lambda) - 1/(H_D,k + H_v,k + lambda)]
//   fisherrf     sum_k H_v,k / (H_D,k + lambda)
//   breyer       unobserved voxels of a TSDF of the views taken, inside the target box, hit by the
//                candidate's rays (tsdf_grid.hpp)
//   random       a seeded uniform score per candidate, the argmax is chosen
//   fixed        no active view: the result says that no view is chosen
// k runs over the 3 N coordinates of the Gaussian means; H_v is the candidate's Fisher diagonal of
// rendered depth over the means (common/splat, the same FisherSettings as mapping's H_D).

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/splat/fisher_diagonal.hpp"
#include "agdds/splat/gaussian_map.hpp"
#include "agdds/view_selection/tsdf_grid.hpp"

namespace agdds::view_selection {

enum class Method { activegrasp, fisherrf, breyer, random, fixed };

/// "activegrasp", "fisherrf", "breyer", "random", "fixed".
const char* method_name(Method method);
/// The method of that name, or nullopt for an unknown name.
std::optional<Method> parse_method(const std::string& name);

/// The arm's check of a candidate camera pose (world_T_camera, OpenCV optical frame): "" when the
/// camera can be brought there, else the reason it cannot (counted per distinct reason).
using ReachabilityCheck = std::function<std::string(const geometry::Pose& world_T_camera)>;

/// Per-Gaussian rows of 3 numbers (x, y, z of the world mean), the layout of FisherDiagonal::means.
using MeanRows = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct SelectorSettings {
  int thread_count = 2;          ///< threads scoring candidates (the caller's thread counts as one), >= 1
  splat::FisherSettings fisher;  ///< what H_v counts: keep it equal to mapping's (depth only by default)
  TsdfSettings tsdf;             ///< the breyer method's grid and rays
  /// activegrasp only: compute H_v from only the Gaussians that can reach the pixels the Gaussians
  /// with a non-zero J can touch, over an image rectangle around those pixels (grown and centred on
  /// the principal point so that the renderer's Jacobian clamp treats each of them as in the full
  /// image) instead of the whole map and image. Only those pixels add to the H_v of those
  /// Gaussians, so the score is the full-image score up to float summation order (tested); a
  /// candidate that sees none of them scores 0 without rendering. See docs/view_selection.md.
  bool crop_to_gradient_support = true;

  /// Empty string when usable, else the reason.
  std::string validate() const;
};

/// Everything one selection needs. Pointers are borrowed for the duration of select(); what a
/// method does not use may be null (activegrasp: map, h_d, entropy_gradient; fisherrf: map, h_d;
/// breyer: views_taken, target_box; random and fixed: nothing beyond the centre).
struct SelectionInput {
  Method method = Method::activegrasp;
  Eigen::Vector3d target_centre = Eigen::Vector3d::Zero();  ///< sphere centre of the candidates, world, m
  int candidate_count = 192;     ///< candidates drawn (before the reachability filter), >= 1
  std::uint32_t seed = 0;        ///< candidate sampling and the random method's scores
  double lambda = 1e-4;          ///< prior precision added to H_D, > 0
  /// Intrinsics at which a candidate's H_v (and breyer's rays) are computed: mapping's training
  /// resolution (160 x 120 of the 320 x 240 camera by default).
  camera::PinholeCamera camera;

  const splat::GaussianMap* map = nullptr;        ///< the map version being scored
  const splat::FisherDiagonal* h_d = nullptr;     ///< H_D of that version, map->size() rows
  const MeanRows* entropy_gradient = nullptr;     ///< J = d eta / d means, map->size() rows
  const std::vector<DepthView>* views_taken = nullptr;  ///< breyer: depth of the views captured so far
  std::optional<AxisBox> target_box;              ///< breyer: the target's box (world)

  /// Null accepts every candidate.
  ReachabilityCheck reachable;
};

struct CandidateScore {
  geometry::Pose world_T_camera = geometry::Pose::Identity();
  bool reachable = false;
  std::string unreachable_reason;  ///< empty when reachable
  double score = 0.0;              ///< the method's score; 0 for unreachable candidates
};

struct SelectionResult {
  /// Empty on success, else why no selection was made (bad input, no reachable candidate); the
  /// other fields then describe how far it got.
  std::string failure;
  bool ok() const { return failure.empty(); }

  Method method = Method::activegrasp;
  bool view_chosen = false;        ///< false for the fixed method (and on failure)
  int chosen_index = -1;           ///< into candidates; the lowest index among equal best scores
  geometry::Pose chosen_world_T_camera = geometry::Pose::Identity();
  double chosen_score = 0.0;
  std::vector<CandidateScore> candidates;          ///< every sampled candidate, in sampling order
  int reachable_count = 0;
  std::map<std::string, int> unreachable_reasons;  ///< reason -> candidates refused for it
  double sampling_seconds = 0.0;   ///< sampling and the reachability checks (wall clock)
  double scoring_seconds = 0.0;    ///< H_v / rays and scores of the reachable candidates
  double total_seconds = 0.0;      ///< the whole select() call
};

/// Why `input` cannot be scored, or "" when it can (sizes of map, H_D and J agree, entries are
/// finite, H_D >= 0, the centre is finite, lambda > 0, candidate_count >= 1, the camera is valid,
/// breyer's views and box are present and valid). Does not run the reachability check.
std::string input_refusal(const SelectionInput& input);

/// The activegrasp score of one view from its H_v: 1/2 sum_k J_k^2 H_v,k / ((H_D,k + lambda)
/// (H_D,k + H_v,k + lambda)), the same value as the reciprocal difference without its
/// cancellation. Preconditions: equal row counts, lambda > 0 (not checked here).
double activegrasp_score(const MeanRows& entropy_gradient, const MeanRows& h_d, const MeanRows& h_v, double lambda);
/// The fisherrf score sum_k H_v,k / (H_D,k + lambda). Same preconditions.
double fisherrf_score(const MeanRows& h_d, const MeanRows& h_v, double lambda);

/// J as the inference service sends it (EntropyGradient: the Gaussians with a non-zero gradient
/// and 3 values each, x y z) scattered into `out` (gaussian_count rows, zero elsewhere). Returns ""
/// or why not (then `out` is unspecified): grad_means.size() != 3 indices.size(), an index >=
/// gaussian_count or repeated, a non-finite value, gaussian_count < 0.
std::string scatter_entropy_gradient(int gaussian_count, const std::vector<std::uint32_t>& indices,
                                     const std::vector<float>& grad_means, MeanRows& out);

/// Holds the thread pool, one renderer and one H_v buffer per thread; reuse it across selections.
/// Not thread-safe: one select() at a time. Results are bitwise identical for any thread count.
class ViewSelector {
 public:
  /// Precondition (throws std::invalid_argument): settings.validate() is empty.
  explicit ViewSelector(const SelectorSettings& settings = {});
  ~ViewSelector();
  ViewSelector(const ViewSelector&) = delete;
  ViewSelector& operator=(const ViewSelector&) = delete;

  /// Samples input.candidate_count views with views::sample_candidate_views (std::mt19937 seeded
  /// with input.seed), runs the reachability check on each (on the calling thread, in order), scores
  /// the reachable ones in parallel and picks the best. Bad input and "no reachable candidate"
  /// come back as result.failure, never as an exception (an exception thrown by the caller's
  /// reachability check is caught and reported as that candidate's reason).
  SelectionResult select(const SelectionInput& input);

  /// The same over the caller's candidate poses instead of sampled ones (input.candidate_count is
  /// ignored; the random method's scores still come from input.seed).
  SelectionResult select_among(const SelectionInput& input, const std::vector<geometry::Pose>& candidate_poses);

  const SelectorSettings& settings() const { return settings_; }

 private:
  struct Workers;
  SelectionResult filter_and_score(const SelectionInput& input, const std::vector<geometry::Pose>& poses,
                                   double start_seconds_ago);
  SelectorSettings settings_;
  std::unique_ptr<Workers> workers_;
};

}  // namespace agdds::view_selection
