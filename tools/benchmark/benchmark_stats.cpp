#include "benchmark_stats.hpp"

#include "agdds/grasp_eval/grasp_eval_metrics.hpp"
#include "grasp_dataset_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

namespace agdds::benchmark {
namespace {

using json = nlohmann::json;

// The last line per (policy, seed): a re-run of an episode replaces it. An interrupted episode
// (SIGINT/SIGTERM: someone stopped the run) is no outcome of the system and is left out; the
// runner retries it when the run resumes.
std::map<std::pair<std::string, std::uint32_t>, EpisodeLine> latest(const std::vector<EpisodeLine>& lines) {
  std::map<std::pair<std::string, std::uint32_t>, EpisodeLine> out;
  for (const auto& l : lines)
    if (!l.interrupted) out[{l.policy, l.seed}] = l;
  return out;
}

}  // namespace

EpisodeLine parse_episode_line(const json& j) {
  for (const char* k : {"method", "seed", "completed"})
    if (!j.contains(k)) throw std::invalid_argument(std::string("episode line without '") + k + "'");
  EpisodeLine l;
  l.policy = j.at("method").get<std::string>();
  if (j.contains("tag") && !j.at("tag").get<std::string>().empty()) l.policy += "-" + j.at("tag").get<std::string>();
  // Another execution rule is another policy: its episodes never merge into the plain one's row.
  if (const double w = j.value("min_grasp_width_m", 0.0); w > 0) {
    char mm[32];
    std::snprintf(mm, sizeof mm, "-minwidth%gmm", w * 1000.0);
    l.policy += mm;
  }
  l.seed = j.at("seed").get<std::uint32_t>();
  l.completed = j.at("completed").get<bool>();
  l.grasp_model = j.value("grasp_model", std::string());
  l.scene = j.value("scene", std::string());
  l.num_objects = j.value("num_objects", 0);
  if (l.completed) {
    l.outcome = j.at("outcome").get<std::string>();
    l.p_success = j.value("p_success", 0.0);
  } else {
    l.failure = j.contains("failure") ? j.at("failure").value("reason", std::string()) : std::string();
    l.interrupted = j.value("interrupted", false);
  }
  if (j.contains("times"))
    for (const auto& [k, v] : j.at("times").items()) l.times[k] = v.get<double>();
  return l;
}

std::string dataset_split(const EpisodeLine& l) {
  if (l.scene.empty() || l.seed >= grasp_dataset::kFirstHeldOutSeed) return "";
  const grasp_dataset::SceneChoice c = grasp_dataset::scene_choice(l.seed);
  // A single-object episode makes one object whatever its --objects said.
  const bool same = c.kind == l.scene && (l.scene == "single" || c.objects == l.num_objects);
  return same ? grasp_dataset::split_of(l.seed) : "";
}

bool may_be_trained_on(const EpisodeLine& l) {
  const std::string split = dataset_split(l);
  return split == "train" || split == "validation";
}

std::vector<EpisodeLine> held_out_lines(const std::vector<EpisodeLine>& lines) {
  std::vector<EpisodeLine> out;
  for (const auto& l : lines)
    if (!may_be_trained_on(l)) out.push_back(l);
  return out;
}

std::vector<EpisodeLine> lines_in_seed_range(const std::vector<EpisodeLine>& lines, std::uint32_t first, std::uint32_t end) {
  std::vector<EpisodeLine> out;
  for (const auto& l : lines)
    if (l.seed >= first && l.seed < end) out.push_back(l);
  return out;
}

Interval wilson_interval(int k, int n) {
  if (n <= 0) return {0, 1};
  const double z = 1.96, p = double(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1 + z2 / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double mcnemar_exact_p(int b, int c) {
  const int n = b + c;
  if (n == 0) return 1.0;
  const int k = std::min(b, c);
  // P(X <= k) for X ~ Bin(n, 1/2), summed in log space for large n.
  double cdf = 0;
  for (int i = 0; i <= k; ++i)
    cdf += std::exp(std::lgamma(n + 1.0) - std::lgamma(i + 1.0) - std::lgamma(n - i + 1.0) - n * std::log(2.0));
  return std::min(1.0, 2 * cdf);
}

std::vector<PolicyRow> policy_table(const std::vector<EpisodeLine>& lines) {
  std::map<std::string, PolicyRow> rows;
  std::map<std::string, std::pair<std::vector<double>, std::vector<bool>>> executed;
  std::map<std::string, int> timed;
  for (const auto& [key, l] : latest(lines)) {
    PolicyRow& r = rows[l.policy];
    r.policy = l.policy;
    ++r.episodes;
    // An episode that failed before sampling grasps names no model: it cannot mix models either.
    if (l.completed || !l.grasp_model.empty()) r.grasp_models.insert(l.grasp_model);
    if (!l.completed) {
      ++r.not_completed;
      continue;
    }
    if (l.outcome == "success") ++r.success;
    else if (l.outcome == "drop") ++r.drop;
    else if (l.outcome == "fail") ++r.fail;
    else ++r.invalid;
    if (l.outcome != "invalid") {
      executed[l.policy].first.push_back(l.p_success);
      executed[l.policy].second.push_back(l.outcome == "success");
    }
    for (const auto& [k, v] : l.times) r.mean_times[k] += v;
    ++timed[l.policy];
  }
  std::vector<PolicyRow> out;
  for (auto& [name, r] : rows) {
    r.sr = r.episodes ? double(r.success) / r.episodes : 0;
    r.sr_ci = wilson_interval(r.success, r.episodes);
    r.executed = static_cast<int>(executed[name].first.size());
    r.executed_p = executed[name].first;
    r.executed_success = executed[name].second;
    r.ece = r.executed ? grasp_eval::calibrate(r.executed_p, r.executed_success, 10).expected_calibration_error : 0.0;
    r.auc = grasp_eval::roc_auc(r.executed_p, r.executed_success);
    for (auto& [k, v] : r.mean_times) v /= std::max(1, timed[name]);
    const double total = r.mean_times.count("total_s") ? r.mean_times.at("total_s") : 0;
    r.view_selection_share = total > 0 && r.mean_times.count("view_selection_s") ? r.mean_times.at("view_selection_s") / total : 0;
    out.push_back(r);
  }
  return out;
}

std::vector<PairedComparison> paired_comparisons(const std::vector<EpisodeLine>& lines, const std::string& reference) {
  const auto by_key = latest(lines);
  std::set<std::string> policies;
  for (const auto& [key, l] : by_key) policies.insert(key.first);
  std::vector<PairedComparison> out;
  for (const auto& baseline : policies) {
    if (baseline == reference) continue;
    PairedComparison c;
    c.baseline = baseline;
    int ref_success = 0, base_success = 0;
    for (const auto& [key, l] : by_key) {
      if (key.first != reference) continue;
      auto other = by_key.find({baseline, key.second});
      if (other == by_key.end()) continue;
      ++c.common_seeds;
      const bool a = l.completed && l.outcome == "success";
      const bool b = other->second.completed && other->second.outcome == "success";
      ref_success += a;
      base_success += b;
      c.reference_wins += a && !b;
      c.baseline_wins += b && !a;
    }
    if (c.common_seeds) c.sr_difference = double(ref_success - base_success) / c.common_seeds;
    c.mcnemar_p = mcnemar_exact_p(c.reference_wins, c.baseline_wins);
    out.push_back(c);
  }
  return out;
}

}  // namespace agdds::benchmark
