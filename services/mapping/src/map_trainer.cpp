#include "agdds/mapping/map_trainer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace agdds::mapping {
namespace {

std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

// Uniform integer in [0, n) (n >= 1); modulo bias is negligible for frame counts.
std::size_t uniform_below(std::uint64_t& state, std::size_t n) {
  return static_cast<std::size_t>(splitmix64(state) % static_cast<std::uint64_t>(n));
}

bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

std::string MapTrainerSettings::validate() const {
  if (const std::string a = adam.validate(); !a.empty()) return "adam: " + a;
  for (double w : {loss.rgb_l1, loss.rgb_dssim, loss.depth_l1, loss.target_bce})
    if (!finite_nonneg(w)) return "loss weights must be finite and >= 0";
  if (thread_count < 1) return "thread_count must be >= 1";
  if (refine_every < 1) return "refine_every must be >= 1";
  if (!(prune_opacity >= 0.0 && prune_opacity < 1.0)) return "prune_opacity must be in [0, 1)";
  if (!finite_nonneg(densify_grad_threshold)) return "densify_grad_threshold must be finite and >= 0";
  if (!(densify_top_fraction >= 0.0 && densify_top_fraction <= 1.0)) return "densify_top_fraction must be in [0, 1]";
  if (!finite_nonneg(clone_offset_sigmas)) return "clone_offset_sigmas must be finite and >= 0";
  if (!finite_nonneg(split_sigma_m)) return "split_sigma_m must be finite and >= 0";
  if (max_gaussians < 0) return "max_gaussians must be >= 0";
  if (opacity_reset_every < 0) return "opacity_reset_every must be >= 0";
  if (opacity_reset_every > 0 && !(opacity_reset_at >= 0 && opacity_reset_at < opacity_reset_every))
    return "opacity_reset_at must be in [0, opacity_reset_every)";
  if (opacity_reset_every > 0 && !(opacity_reset_value > prune_opacity && opacity_reset_value < 1.0))
    return "opacity_reset_value must be in (prune_opacity, 1)";
  return {};
}

MapTrainer::MapTrainer(splat::GaussianMap initial_map, const MapTrainerSettings& settings)
    : settings_(settings),
      map_(std::move(initial_map)),
      adam_((settings.validate().empty() ? settings.adam : throw std::invalid_argument(
                                                                 "MapTrainer: " + settings.validate())),
            map_.size(), std::max(1, settings.thread_count)),
      renderer_(splat::RenderSettings{settings.thread_count}),
      loss_(settings.loss, SsimSettings{}, settings.thread_count),
      rng_state_(settings.seed) {
  if (const std::string m = map_.validate(); !m.empty()) throw std::invalid_argument("MapTrainer: initial map: " + m);
  const std::size_t n = static_cast<std::size_t>(map_.size());
  grad_norm_sum_.assign(n, 0.0);
  grad_count_.assign(n, 0);
  grad_dir_sum_.assign(3 * n, 0.0);
}

void MapTrainer::add_frame(TrainingFrame frame) {
  if (const std::string e = frame.validate(); !e.empty()) throw std::invalid_argument("MapTrainer::add_frame: " + e);
  frames_.push_back(std::move(frame));
}

int MapTrainer::next_frame_index() {
  if (order_pos_ >= order_.size()) {
    order_.resize(frames_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
    for (std::size_t i = order_.size(); i > 1; --i) std::swap(order_[i - 1], order_[uniform_below(rng_state_, i)]);
    order_pos_ = 0;
  }
  return order_[order_pos_++];
}

const TrainingFrame& MapTrainer::with_ignored_pixels_as_rendered(const TrainingFrame& frame) {
  if (frame.ignore_mask.empty()) return frame;
  // An ignored pixel "observes" what the map renders there (clamped to the valid range), so its
  // L1 and BCE terms are zero and SSIM windows see no difference there; depth has no return.
  scratch_frame_ = frame;  // reuses the buffers' capacity after the first step
  auto clamp01 = [](float v) { return std::min(1.0f, std::max(0.0f, v)); };
  for (std::size_t i = 0; i < frame.ignore_mask.size(); ++i) {
    if (frame.ignore_mask[i] == 0) continue;
    for (std::size_t k = 0; k < 3; ++k) scratch_frame_.rgb[3 * i + k] = clamp01(rendered_.rgb[3 * i + k]);
    scratch_frame_.target_mask[i] = clamp01(rendered_.target[i]);
  }
  return scratch_frame_;
}

LossTerms MapTrainer::train(int steps, const ProgressCallback& progress) {
  if (steps < 0) throw std::invalid_argument("MapTrainer::train: steps must be >= 0");
  LossTerms last;
  if (steps == 0) return last;
  if (frames_.empty()) throw std::logic_error("MapTrainer::train: no frames added");
  for (int s = 0; s < steps; ++s) {
    const TrainingFrame& frame = frames_[static_cast<std::size_t>(next_frame_index())];
    renderer_.render(map_, frame.camera, frame.world_T_camera, rendered_);
    last = loss_.evaluate(rendered_, with_ignored_pixels_as_rendered(frame), dL_);
    renderer_.backward(map_, dL_, grad_);
    for (int i = 0; i < map_.size(); ++i) {
      const double gx = grad_.means(i, 0), gy = grad_.means(i, 1), gz = grad_.means(i, 2);
      const double norm = std::sqrt(gx * gx + gy * gy + gz * gz);
      if (norm > 0.0) {
        grad_norm_sum_[static_cast<std::size_t>(i)] += norm;
        ++grad_count_[static_cast<std::size_t>(i)];
        grad_dir_sum_[3 * static_cast<std::size_t>(i)] += gx;
        grad_dir_sum_[3 * static_cast<std::size_t>(i) + 1] += gy;
        grad_dir_sum_[3 * static_cast<std::size_t>(i) + 2] += gz;
      }
    }
    adam_.step(map_, grad_);
    const int done = step_;
    ++step_;
    if (step_ % settings_.refine_every == 0) refine();
    if (settings_.opacity_reset_every > 0 && step_ % settings_.opacity_reset_every == settings_.opacity_reset_at) {
      reset_opacities();
      ++opacity_resets_;
    }
    if (progress) progress(done, last.total, map_.size());
  }
  return last;
}

int MapTrainer::reset_opacities() {
  const double v = settings_.opacity_reset_value;
  const float cap = static_cast<float>(std::log(v / (1.0 - v)));
  int lowered = 0;
  for (int i = 0; i < map_.size(); ++i)
    if (map_.opacity_logits[i] > cap) {
      map_.opacity_logits[i] = cap;
      ++lowered;
    }
  adam_.zero_opacity_moments();
  return lowered;
}

RefineStats MapTrainer::refine() {
  const int n = map_.size();
  RefineStats stats;
  std::vector<int> survivors;
  survivors.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double opacity = 1.0 / (1.0 + std::exp(-static_cast<double>(map_.opacity_logits[i])));
    if (opacity < settings_.prune_opacity)
      ++stats.pruned;
    else
      survivors.push_back(i);
  }

  // Candidates for duplication: survivors above the threshold, largest mean norm first.
  std::vector<std::pair<double, int>> candidates;
  for (int i : survivors) {
    const int c = grad_count_[static_cast<std::size_t>(i)];
    if (c == 0) continue;
    const double mean_norm = grad_norm_sum_[static_cast<std::size_t>(i)] / c;
    if (mean_norm > settings_.densify_grad_threshold) candidates.emplace_back(mean_norm, i);
  }
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::size_t budget = static_cast<std::size_t>(
      std::floor(settings_.densify_top_fraction * static_cast<double>(survivors.size())));
  const std::size_t room = static_cast<std::size_t>(std::max(0, settings_.max_gaussians - static_cast<int>(survivors.size())));
  budget = std::min({budget, room, candidates.size()});
  std::vector<int> clones;
  clones.reserve(budget);
  for (std::size_t k = 0; k < budget; ++k) clones.push_back(candidates[k].second);
  std::sort(clones.begin(), clones.end());  // appended in row order
  stats.duplicated = static_cast<int>(clones.size());

  const int m = static_cast<int>(survivors.size() + clones.size());
  splat::GaussianMap next;
  next.resize(m);
  std::vector<int> source_row(static_cast<std::size_t>(m), -1);
  auto copy_row = [&](int dst, int src) {
    next.means.row(dst) = map_.means.row(src);
    next.log_scales[dst] = map_.log_scales[src];
    next.opacity_logits[dst] = map_.opacity_logits[src];
    next.colors.row(dst) = map_.colors.row(src);
    next.target_logits[dst] = map_.target_logits[src];
  };
  for (std::size_t r = 0; r < survivors.size(); ++r) {
    copy_row(static_cast<int>(r), survivors[r]);
    source_row[r] = survivors[r];
  }
  // Row of each survivor in `next` (a split also changes the survivor's own row).
  std::vector<int> next_row(static_cast<std::size_t>(n), -1);
  for (std::size_t r = 0; r < survivors.size(); ++r) next_row[static_cast<std::size_t>(survivors[r])] = static_cast<int>(r);
  const float split_log_shrink = static_cast<float>(std::log(1.6));
  for (std::size_t k = 0; k < clones.size(); ++k) {
    const int dst = static_cast<int>(survivors.size() + k);
    const int src = clones[k];
    copy_row(dst, src);
    const std::size_t s3 = 3 * static_cast<std::size_t>(src);
    const double dx = grad_dir_sum_[s3], dy = grad_dir_sum_[s3 + 1], dz = grad_dir_sum_[s3 + 2];
    const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double sigma = std::exp(static_cast<double>(map_.log_scales[src]));
    const bool split = settings_.split_sigma_m > 0.0 && sigma > settings_.split_sigma_m;
    if (len > 0.0) {
      const double step = settings_.clone_offset_sigmas * sigma / len;
      next.means(dst, 0) = static_cast<float>(map_.means(src, 0) - step * dx);
      next.means(dst, 1) = static_cast<float>(map_.means(src, 1) - step * dy);
      next.means(dst, 2) = static_cast<float>(map_.means(src, 2) - step * dz);
      if (split) {  // the other half goes the other way
        const int own = next_row[static_cast<std::size_t>(src)];
        next.means(own, 0) = static_cast<float>(map_.means(src, 0) + step * dx);
        next.means(own, 1) = static_cast<float>(map_.means(src, 1) + step * dy);
        next.means(own, 2) = static_cast<float>(map_.means(src, 2) + step * dz);
      }
    }
    if (split) {
      next.log_scales[dst] -= split_log_shrink;
      next.log_scales[next_row[static_cast<std::size_t>(src)]] -= split_log_shrink;
      ++stats.split;
    }
  }
  map_ = std::move(next);
  adam_.remap_rows(source_row);

  const std::size_t sz = static_cast<std::size_t>(m);
  grad_norm_sum_.assign(sz, 0.0);
  grad_count_.assign(sz, 0);
  grad_dir_sum_.assign(3 * sz, 0.0);
  totals_.pruned += stats.pruned;
  totals_.duplicated += stats.duplicated;
  totals_.split += stats.split;
  return stats;
}

void MapTrainer::add_gaussians(const splat::GaussianMap& extra) {
  if (const std::string e = extra.validate(); !e.empty()) throw std::invalid_argument("MapTrainer::add_gaussians: " + e);
  if (extra.size() == 0) return;
  const int n = map_.size(), m = n + extra.size();
  splat::GaussianMap next;
  next.resize(m);
  next.means << map_.means, extra.means;
  next.log_scales << map_.log_scales, extra.log_scales;
  next.opacity_logits << map_.opacity_logits, extra.opacity_logits;
  next.colors << map_.colors, extra.colors;
  next.target_logits << map_.target_logits, extra.target_logits;
  std::vector<int> source_row(static_cast<std::size_t>(m), -1);
  for (int i = 0; i < n; ++i) source_row[static_cast<std::size_t>(i)] = i;
  map_ = std::move(next);
  adam_.remap_rows(source_row);
  const std::size_t sz = static_cast<std::size_t>(m);
  grad_norm_sum_.resize(sz, 0.0);
  grad_count_.resize(sz, 0);
  grad_dir_sum_.resize(3 * sz, 0.0);
}

}  // namespace agdds::mapping
