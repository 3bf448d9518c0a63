#include "agdds/view_selection/view_selector.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <random>
#include <stdexcept>

#include "agdds/splat/splat_renderer.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "agdds/views/candidate_views.hpp"

namespace agdds::view_selection {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

bool uses_map(Method m) { return m == Method::activegrasp || m == Method::fisherrf; }

std::string rows_refusal(const char* what, const MeanRows* rows, int expected_rows, bool non_negative) {
  if (rows == nullptr) return std::string(what) + " is missing";
  if (rows->rows() != expected_rows)
    return std::string(what) + " has " + std::to_string(rows->rows()) + " rows, the map " +
           std::to_string(expected_rows) + " Gaussians";
  if (!rows->allFinite()) return std::string(what) + " has non-finite entries";
  if (non_negative && (rows->array() < 0.0).any()) return std::string(what) + " has negative entries";
  return {};
}

}  // namespace

const char* method_name(Method method) {
  switch (method) {
    case Method::activegrasp: return "activegrasp";
    case Method::fisherrf: return "fisherrf";
    case Method::breyer: return "breyer";
    case Method::random: return "random";
    case Method::fixed: return "fixed";
  }
  return "unknown";
}

std::optional<Method> parse_method(const std::string& name) {
  for (Method m : {Method::activegrasp, Method::fisherrf, Method::breyer, Method::random, Method::fixed})
    if (name == method_name(m)) return m;
  return std::nullopt;
}

std::string SelectorSettings::validate() const {
  if (thread_count < 1) return "thread_count must be >= 1";
  if (!(fisher.color_weight >= 0.0) || !std::isfinite(fisher.color_weight)) return "fisher.color_weight must be >= 0";
  return tsdf.validate();
}

std::string input_refusal(const SelectionInput& input) {
  switch (input.method) {
    case Method::activegrasp: case Method::fisherrf: case Method::breyer: case Method::random: case Method::fixed:
      break;
    default:
      return "unknown method " + std::to_string(static_cast<int>(input.method));
  }
  if (!input.target_centre.allFinite()) return "target centre is not finite";
  if (input.method == Method::fixed) return {};
  if (input.candidate_count < 1) return "candidate_count must be >= 1";
  if (!(input.lambda > 0.0) || !std::isfinite(input.lambda)) return "lambda must be > 0 and finite";
  if (const std::string e = input.camera.validate(); !e.empty()) return "camera: " + e;
  if (uses_map(input.method)) {
    if (input.map == nullptr) return "the map is missing";
    if (const std::string e = input.map->validate(); !e.empty()) return "map: " + e;
    const int n = input.map->size();
    if (input.h_d == nullptr) return "H_D is missing";
    if (std::string e = rows_refusal("H_D", &input.h_d->means, n, true); !e.empty()) return e;
    if (input.method == Method::activegrasp)
      if (std::string e = rows_refusal("the entropy gradient J", input.entropy_gradient, n, false); !e.empty())
        return e;
  }
  if (input.method == Method::breyer) {
    if (!input.target_box) return "breyer needs the target box";
    if (const std::string e = input.target_box->validate(); !e.empty()) return "target box: " + e;
    if (input.views_taken == nullptr || input.views_taken->empty()) return "breyer needs the depth of the views taken";
    for (std::size_t v = 0; v < input.views_taken->size(); ++v)
      if (const std::string e = (*input.views_taken)[v].validate(); !e.empty())
        return "view taken " + std::to_string(v) + ": " + e;
  }
  return {};
}

double activegrasp_score(const MeanRows& entropy_gradient, const MeanRows& h_d, const MeanRows& h_v, double lambda) {
  const auto prior = h_d.array() + lambda;
  return 0.5 * (entropy_gradient.array().square() * h_v.array() / (prior * (prior + h_v.array()))).sum();
}

double fisherrf_score(const MeanRows& h_d, const MeanRows& h_v, double lambda) {
  return (h_v.array() / (h_d.array() + lambda)).sum();
}

struct ViewSelector::Workers {
  explicit Workers(int thread_count) : pool(thread_count) {
    for (int t = 0; t < thread_count; ++t) {
      // One thread per renderer: the parallelism is over candidates, so each renders alone and its
      // H_v is the same whatever the selector's thread count.
      renderers.push_back(std::make_unique<splat::SplatRenderer>(splat::RenderSettings{1}));
    }
    h_v.resize(thread_count);
    visit_stamps.resize(thread_count);
  }
  splat::ThreadPool pool;
  std::vector<std::unique_ptr<splat::SplatRenderer>> renderers;
  std::vector<splat::FisherDiagonal> h_v;
  std::vector<std::vector<std::uint32_t>> visit_stamps;
};

ViewSelector::ViewSelector(const SelectorSettings& settings)
    : settings_(settings.validate().empty() ? settings
                                            : throw std::invalid_argument("ViewSelector: " + settings.validate())),
      workers_(std::make_unique<Workers>(settings.thread_count)) {}

ViewSelector::~ViewSelector() = default;

SelectionResult ViewSelector::select(const SelectionInput& input) {
  const Clock::time_point t_start = Clock::now();
  std::vector<geometry::Pose> poses;
  if (input_refusal(input).empty() && input.method != Method::fixed) {
    std::mt19937 rng(input.seed);
    poses = views::sample_candidate_views(input.target_centre, input.candidate_count, rng);
  }
  return filter_and_score(input, poses, seconds_since(t_start));
}

SelectionResult ViewSelector::select_among(const SelectionInput& input,
                                           const std::vector<geometry::Pose>& candidate_poses) {
  return filter_and_score(input, candidate_poses, 0.0);
}

SelectionResult ViewSelector::filter_and_score(const SelectionInput& input, const std::vector<geometry::Pose>& poses,
                                               double start_seconds_ago) {
  const Clock::time_point t_start =
      Clock::now() - std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(start_seconds_ago));
  SelectionResult result;
  result.method = input.method;
  auto finish = [&](std::string failure) {
    result.failure = std::move(failure);
    result.total_seconds = seconds_since(t_start);
    return result;
  };
  if (std::string why = input_refusal(input); !why.empty()) return finish(std::move(why));
  if (input.method == Method::fixed) return finish({});

  // The reachability filter, in sampling order on this thread.
  std::vector<int> reachable_indices;
  result.candidates.resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    CandidateScore& c = result.candidates[i];
    c.world_T_camera = poses[i];
    if (input.reachable) {
      try {
        c.unreachable_reason = input.reachable(poses[i]);
      } catch (const std::exception& e) {
        c.unreachable_reason = std::string("reachability check failed: ") + e.what();
      } catch (...) {
        c.unreachable_reason = "reachability check failed";
      }
    }
    c.reachable = c.unreachable_reason.empty();
    if (c.reachable) {
      reachable_indices.push_back(static_cast<int>(i));
    } else {
      ++result.unreachable_reasons[c.unreachable_reason];
    }
  }
  result.reachable_count = static_cast<int>(reachable_indices.size());
  result.sampling_seconds = seconds_since(t_start);
  if (reachable_indices.empty())
    return finish("no reachable candidate among " + std::to_string(poses.size()) + " sampled");

  // Scores of the reachable candidates; each depends only on its own candidate (deterministic for
  // any thread count).
  const Clock::time_point t_scoring = Clock::now();
  const int task_count = result.reachable_count;
  std::string scoring_failure;
  switch (input.method) {
    case Method::activegrasp:
    case Method::fisherrf: {
      std::vector<std::string> errors(task_count);
      workers_->pool.parallel_for(task_count, [&](int task, int thread) {
        CandidateScore& c = result.candidates[reachable_indices[task]];
        splat::FisherDiagonal& h_v = workers_->h_v[thread];
        try {
          workers_->renderers[thread]->fisher_means(*input.map, input.camera, c.world_T_camera, settings_.fisher, h_v);
        } catch (const std::exception& e) {
          errors[task] = e.what();
          return;
        }
        c.score = input.method == Method::activegrasp
                      ? activegrasp_score(*input.entropy_gradient, input.h_d->means, h_v.means, input.lambda)
                      : fisherrf_score(input.h_d->means, h_v.means, input.lambda);
      });
      for (const std::string& e : errors)
        if (!e.empty()) {
          scoring_failure = "H_v failed: " + e;
          break;
        }
      break;
    }
    case Method::breyer: {
      std::optional<TsdfGrid> grid;
      try {
        grid.emplace(*input.target_box, settings_.tsdf);
      } catch (const std::exception& e) {
        return finish(e.what());
      }
      for (const DepthView& v : *input.views_taken) grid->integrate(v);
      workers_->pool.parallel_for(task_count, [&](int task, int thread) {
        CandidateScore& c = result.candidates[reachable_indices[task]];
        c.score = grid->count_unobserved_hits(input.camera, c.world_T_camera, *input.target_box,
                                              workers_->visit_stamps[thread]);
      });
      break;
    }
    case Method::random: {
      // Its own generator, so the scores do not depend on how the candidates were obtained.
      std::seed_seq seq{input.seed, 0x72616e64u};
      std::mt19937 rng(seq);
      std::uniform_real_distribution<double> uniform(0.0, 1.0);
      for (int index : reachable_indices) result.candidates[index].score = uniform(rng);
      break;
    }
    case Method::fixed:
      break;
  }
  result.scoring_seconds = seconds_since(t_scoring);
  if (!scoring_failure.empty()) return finish(std::move(scoring_failure));

  for (int index : reachable_indices)
    if (!std::isfinite(result.candidates[index].score))
      return finish("the score of candidate " + std::to_string(index) + " is not finite");
  int best = reachable_indices.front();
  for (int index : reachable_indices)
    if (result.candidates[index].score > result.candidates[best].score) best = index;
  result.view_chosen = true;
  result.chosen_index = best;
  result.chosen_world_T_camera = result.candidates[best].world_T_camera;
  result.chosen_score = result.candidates[best].score;
  return finish({});
}

}  // namespace agdds::view_selection
