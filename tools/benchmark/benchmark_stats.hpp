#pragma once
// The benchmark's statistics over episode lines (the orchestrator's --results JSON Lines):
// the seed's Table 4 per policy (Success, Drop, Fail, Invalid, SR, ECE of the executed grasps),
// paired comparisons on the same seeds (wins, exact McNemar test), the time per module.

#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace agdds::benchmark {

/// One episode line as the orchestrator writes it (summary_line).
struct EpisodeLine {
  std::string policy;   ///< method, plus "-" + tag for an ablation setting, plus "-minwidth<W>mm" when the
                        ///< orchestrator passed grasps narrower than W over (--min-grasp-width-mm)
  std::uint32_t seed = 0;
  bool completed = false;
  std::string outcome;  ///< success, drop, fail, invalid (completed episodes)
  double p_success = 0;
  std::string failure;  ///< why it did not complete
  bool interrupted = false;  ///< stopped by SIGINT/SIGTERM: not counted in any table
  std::map<std::string, double> times;  ///< module -> seconds (ModuleTimes::to_json)
  std::string grasp_model;  ///< training-set hash of the grasp model; empty in lines written before it was recorded
  std::string scene;        ///< pile, packed or single; empty when the line does not say
  int num_objects = 0;
};

/// Parses a line; throws std::invalid_argument naming the missing field.
EpisodeLine parse_episode_line(const nlohmann::json& j);

/// The grasp dataset's split ("train", "validation" or "test") when the line's scene is one the
/// grasp dataset's generator makes for that seed (same seed, kind and object count give the same
/// settled pile: docs/grasp_dataset.md), whether or not the committed shards reach that seed yet;
/// "" when it is not, when the seed is in the held-out range (grasp_dataset::kFirstHeldOutSeed on)
/// or when the line does not name its scene. A model trained on the dataset may
/// have seen a "train" or "validation" scene, its views and its labels.
std::string dataset_split(const EpisodeLine& line);

/// Whether a model trained on the grasp dataset may have seen the line's pile: its dataset_split
/// is "train" or "validation".
bool may_be_trained_on(const EpisodeLine& line);

/// The lines whose scene is not a train or validation scene of the grasp dataset.
std::vector<EpisodeLine> held_out_lines(const std::vector<EpisodeLine>& lines);

/// The lines whose seed is in [first, end): an ablation run on fewer seeds than the main table is
/// compared with the main table's lines of the same seeds only.
std::vector<EpisodeLine> lines_in_seed_range(const std::vector<EpisodeLine>& lines, std::uint32_t first, std::uint32_t end);

struct Interval {
  double low = 0, high = 0;
};
/// Wilson score interval of k successes in n trials at 95 % (z = 1.96); [0, 1] when n = 0.
Interval wilson_interval(int k, int n);

/// Two-sided exact McNemar p-value for b and c discordant pairs: min(1, 2 P(X <= min(b, c))), X ~ Bin(b + c, 1/2).
double mcnemar_exact_p(int b, int c);

struct PolicyRow {
  std::string policy;
  int episodes = 0;                 ///< every line, completed or not
  int success = 0, drop = 0, fail = 0, invalid = 0, not_completed = 0;
  double sr = 0;                    ///< success / episodes
  Interval sr_ci;
  double ece = 0;                   ///< over the executed grasps (success vs p_S), 10 bins; 0 when none
  /// Whether p_S ranks the executed grasps: P(p_S of a success > p_S of a failure), ties half
  /// (grasp_eval::roc_auc); 0.5 = no better than chance, NaN without a success or a failure.
  double auc = 0;
  std::vector<double> executed_p;   ///< p_S of each executed grasp
  std::vector<bool> executed_success;
  int executed = 0;                 ///< grasps with a p_S (success, drop, fail)
  std::map<std::string, double> mean_times;  ///< per module, over completed episodes
  double view_selection_share = 0;  ///< mean view selection time / mean total time
  std::set<std::string> grasp_models;  ///< of its episodes ("" for lines that do not record it)
};

/// The table rows, one per policy (sorted by name), and the last line per (policy, seed) wins.
std::vector<PolicyRow> policy_table(const std::vector<EpisodeLine>& lines);

struct PairedComparison {
  std::string baseline;
  int common_seeds = 0;
  int reference_wins = 0;   ///< reference succeeded, baseline did not
  int baseline_wins = 0;
  double sr_difference = 0; ///< reference SR - baseline SR on the common seeds
  double mcnemar_p = 1;
};

/// Every other policy against `reference` on the seeds both ran.
std::vector<PairedComparison> paired_comparisons(const std::vector<EpisodeLine>& lines, const std::string& reference);

}  // namespace agdds::benchmark
