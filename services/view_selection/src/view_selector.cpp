#include "agdds/view_selection/view_selector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <optional>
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

/// What the activegrasp crop needs per map, computed once per selection.
struct SupportOfJ {
  std::vector<int> indices;           ///< Gaussians with a non-zero row of J
  std::vector<double> scale_sq_m2;    ///< s^2 of every Gaussian
};

SupportOfJ support_of(const splat::GaussianMap& map, const MeanRows& j) {
  SupportOfJ s;
  s.scale_sq_m2.resize(map.size());
  for (int i = 0; i < map.size(); ++i) {
    s.scale_sq_m2[i] = std::exp(2.0 * static_cast<double>(map.log_scales[i]));
    if ((j.row(i).array() != 0.0).any()) s.indices.push_back(i);
  }
  return s;
}

/// Conservative pixel footprint of Gaussian i: false when behind the near plane, else its
/// projected centre (u_px, v_px), the offset of its mean from the optical axis (x/z, y/z), and a
/// radius r_px >= the renderer's box half-extent (3 sqrt of the trace of the 2D covariance, which
/// bounds 3 sqrt(lambda_max), without the clamp, plus 2 px).
struct Footprint {
  double u_px, v_px, x_over_z, y_over_z, r_px;
};
bool footprint_of(const splat::GaussianMap& map, const SupportOfJ& s, int i, const Eigen::Matrix3d& R,
                  const Eigen::Vector3d& t, const camera::PinholeCamera& cam, Footprint& f) {
  const Eigen::Vector3d p = R * map.means.row(i).transpose().cast<double>() + t;
  if (p.z() <= cam.near_m) return false;
  f.x_over_z = p.x() / p.z();
  f.y_over_z = p.y() / p.z();
  f.u_px = cam.fx * f.x_over_z + cam.cx;
  f.v_px = cam.fy * f.y_over_z + cam.cy;
  const double k = s.scale_sq_m2[i] / (p.z() * p.z());
  const double a = k * cam.fx * cam.fx * (1.0 + f.x_over_z * f.x_over_z) + 0.3;
  const double c = k * cam.fy * cam.fy * (1.0 + f.y_over_z * f.y_over_z) + 0.3;
  f.r_px = 3.0 * std::sqrt(a + c) + 2.0;
  return true;
}

/// The camera whose image is the rectangle of `cam` that H_v of the support needs (see
/// SelectorSettings::crop_to_gradient_support), and in `reaching` (ascending) every Gaussian that
/// can touch the support's pixel rectangle R: the only ones that shape the rendered values there.
/// nullopt with `none_visible` when no Gaussian of the support can touch the image; nullopt
/// otherwise when the full image is needed.
std::optional<camera::PinholeCamera> support_crop(const splat::GaussianMap& map, const SupportOfJ& s,
                                                  const camera::PinholeCamera& cam, const geometry::Pose& world_T_camera,
                                                  bool& none_visible, std::vector<int>& reaching) {
  none_visible = false;
  reaching.clear();
  const geometry::Pose camera_T_world = world_T_camera.inverse();
  const Eigen::Matrix3d R = camera_T_world.linear();
  const Eigen::Vector3d t = camera_T_world.translation();
  // The rectangle the support can touch, clipped to the image.
  double x0 = cam.width, x1 = 0.0, y0 = cam.height, y1 = 0.0;
  Footprint f;
  for (int i : s.indices) {
    if (!footprint_of(map, s, i, R, t, cam, f)) continue;
    x0 = std::min(x0, f.u_px - f.r_px);
    x1 = std::max(x1, f.u_px + f.r_px);
    y0 = std::min(y0, f.v_px - f.r_px);
    y1 = std::max(y1, f.v_px + f.r_px);
  }
  x0 = std::max(x0, 0.0);
  y0 = std::max(y0, 0.0);
  x1 = std::min(x1, static_cast<double>(cam.width));
  y1 = std::min(y1, static_cast<double>(cam.height));
  if (!(x1 > x0) || !(y1 > y0)) {
    none_visible = true;
    return std::nullopt;
  }
  // Every Gaussian that can reach the rectangle must stay unclamped in the crop: its |x/z| must
  // be within the crop's limit 1.3 (crop width / 2) / fx (and likewise for y).
  double need_x = std::max(std::abs(x0 - cam.cx), std::abs(x1 - cam.cx)) / cam.fx;
  double need_y = std::max(std::abs(y0 - cam.cy), std::abs(y1 - cam.cy)) / cam.fy;
  double clamp_x = 0.0, clamp_y = 0.0;
  for (int i = 0; i < map.size(); ++i) {
    if (!footprint_of(map, s, i, R, t, cam, f)) continue;
    if (f.u_px + f.r_px < x0 || f.u_px - f.r_px > x1 || f.v_px + f.r_px < y0 || f.v_px - f.r_px > y1) continue;
    reaching.push_back(i);
    clamp_x = std::max(clamp_x, std::abs(f.x_over_z));
    clamp_y = std::max(clamp_y, std::abs(f.y_over_z));
  }
  constexpr double kClamp = 1.3, kSafety = 1.01;  // the renderer's factor; margin for its float maths
  need_x = std::max(need_x, kSafety * clamp_x / kClamp);
  need_y = std::max(need_y, kSafety * clamp_y / kClamp);
  // Columns [c0, c1) and rows [r0, r1) symmetric about the principal point, or the full extent.
  int c0 = static_cast<int>(std::floor(cam.cx - need_x * cam.fx)) - 1;
  int c1 = static_cast<int>(std::ceil(cam.cx + need_x * cam.fx)) + 1;
  int r0 = static_cast<int>(std::floor(cam.cy - need_y * cam.fy)) - 1;
  int r1 = static_cast<int>(std::ceil(cam.cy + need_y * cam.fy)) + 1;
  if (c0 <= 0 || c1 >= cam.width) c0 = 0, c1 = cam.width;
  if (r0 <= 0 || r1 >= cam.height) r0 = 0, r1 = cam.height;
  if (c1 - c0 == cam.width && r1 - r0 == cam.height) return std::nullopt;  // the full image
  camera::PinholeCamera crop = cam;
  crop.width = c1 - c0;
  crop.height = r1 - r0;
  crop.cx = cam.cx - c0;
  crop.cy = cam.cy - r0;
  return crop;
}

/// The rows `rows` of `map`, in that order.
void gather_rows(const splat::GaussianMap& map, const std::vector<int>& rows, splat::GaussianMap& out) {
  out.resize(static_cast<int>(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const int i = rows[r];
    out.means.row(r) = map.means.row(i);
    out.log_scales[r] = map.log_scales[i];
    out.opacity_logits[r] = map.opacity_logits[i];
    out.colors.row(r) = map.colors.row(i);
    out.target_logits[r] = map.target_logits[i];
  }
}

/// activegrasp_score over the Gaussians `rows` of the map, with h_v_rows row r the H_v of rows[r].
double activegrasp_score_of_rows(const MeanRows& j, const MeanRows& h_d, const MeanRows& h_v_rows,
                                 const std::vector<int>& rows, double lambda) {
  double sum = 0.0;
  for (std::size_t r = 0; r < rows.size(); ++r)
    for (int k = 0; k < 3; ++k) {
      const double jk = j(rows[r], k), hv = h_v_rows(static_cast<Eigen::Index>(r), k);
      if (jk == 0.0) continue;
      const double prior = h_d(rows[r], k) + lambda;
      sum += jk * jk * hv / (prior * (prior + hv));
    }
  return 0.5 * sum;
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

std::string scatter_entropy_gradient(int gaussian_count, const std::vector<std::uint32_t>& indices,
                                     const std::vector<float>& grad_means, MeanRows& out) {
  if (gaussian_count < 0) return "gaussian count must be >= 0";
  if (grad_means.size() != 3 * indices.size())
    return "the gradient has " + std::to_string(grad_means.size()) + " values for " +
           std::to_string(indices.size()) + " indices (3 each)";
  out.setZero(gaussian_count, 3);
  std::vector<bool> seen(static_cast<std::size_t>(gaussian_count), false);
  for (std::size_t n = 0; n < indices.size(); ++n) {
    const std::uint32_t i = indices[n];
    if (i >= static_cast<std::uint32_t>(gaussian_count))
      return "index " + std::to_string(i) + " is not below the map's " + std::to_string(gaussian_count) + " Gaussians";
    if (seen[i]) return "index " + std::to_string(i) + " appears twice";
    seen[i] = true;
    for (int k = 0; k < 3; ++k) {
      const float g = grad_means[3 * n + k];
      if (!std::isfinite(g)) return "the gradient of Gaussian " + std::to_string(i) + " is not finite";
      out(i, k) = g;
    }
  }
  return {};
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
    reaching.resize(thread_count);
    sub_maps.resize(thread_count);
  }
  splat::ThreadPool pool;
  std::vector<std::unique_ptr<splat::SplatRenderer>> renderers;
  std::vector<splat::FisherDiagonal> h_v;
  std::vector<std::vector<std::uint32_t>> visit_stamps;
  std::vector<std::vector<int>> reaching;       // activegrasp crop: Gaussians reaching the support
  std::vector<splat::GaussianMap> sub_maps;     // and those Gaussians as a map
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
      const bool crop = input.method == Method::activegrasp && settings_.crop_to_gradient_support;
      const SupportOfJ support = crop ? support_of(*input.map, *input.entropy_gradient) : SupportOfJ{};
      workers_->pool.parallel_for(task_count, [&](int task, int thread) {
        CandidateScore& c = result.candidates[reachable_indices[task]];
        splat::FisherDiagonal& h_v = workers_->h_v[thread];
        try {
          if (crop) {
            // Only the Gaussians that reach the support's pixels, over the image rectangle they need.
            bool none_visible = false;
            std::vector<int>& reaching = workers_->reaching[thread];
            const std::optional<camera::PinholeCamera> cropped =
                support_crop(*input.map, support, input.camera, c.world_T_camera, none_visible, reaching);
            if (none_visible) {
              c.score = 0.0;
              return;
            }
            gather_rows(*input.map, reaching, workers_->sub_maps[thread]);
            workers_->renderers[thread]->fisher_means(workers_->sub_maps[thread], cropped ? *cropped : input.camera,
                                                      c.world_T_camera, settings_.fisher, h_v);
            c.score = activegrasp_score_of_rows(*input.entropy_gradient, input.h_d->means, h_v.means, reaching,
                                                input.lambda);
            return;
          }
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
