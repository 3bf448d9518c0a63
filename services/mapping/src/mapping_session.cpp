#include "agdds/mapping/mapping_session.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

namespace agdds::mapping {

std::string MappingSettings::validate() const {
  if (min_views < 1) return "min_views must be >= 1";
  if (steps_per_view < 0) return "steps_per_view must be >= 0";
  if (progress_every < 1) return "progress_every must be >= 1";
  if (!(seed_alpha_threshold >= 0.0 && seed_alpha_threshold <= 1.0)) return "seed_alpha_threshold must be in [0, 1]";
  if (const std::string e = init.validate(); !e.empty()) return "init: " + e;
  if (opacity_reset_at < 0 || (opacity_reset_at > 0 && opacity_reset_at >= steps_per_view))
    return "opacity_reset_at must be in [0, steps_per_view)";
  MapTrainerSettings t = trainer_settings();
  if (t.adam.scene_extent_m <= 0.0) t.adam.scene_extent_m = 1.0;  // resolved from the map later
  if (const std::string e = t.validate(); !e.empty()) return "trainer: " + e;
  if (!(fisher.color_weight >= 0.0)) return "fisher.color_weight must be >= 0";
  return {};
}

MapTrainerSettings MappingSettings::trainer_settings() const {
  MapTrainerSettings t = trainer;
  if (opacity_reset_at > 0) {
    t.opacity_reset_every = steps_per_view;
    t.opacity_reset_at = opacity_reset_at;
  }
  return t;
}

double scene_extent_m(const splat::GaussianMap& map) {
  if (map.size() < 2) return 0.0;
  const Eigen::Vector3f lo = map.means.colwise().minCoeff(), hi = map.means.colwise().maxCoeff();
  return 0.5 * static_cast<double>((hi - lo).norm());
}

MappingSession::MappingSession(std::string episode_id, const MappingSettings& settings)
    : episode_id_(std::move(episode_id)),
      settings_(settings.validate().empty() ? settings
                                            : throw std::invalid_argument("MappingSession: " + settings.validate())),
      renderer_(splat::RenderSettings{settings.trainer.thread_count}) {}

std::string new_view_refusal(std::uint32_t view_id, const TrainingFrame& frame,
                             const std::vector<std::uint32_t>& seen_ids, int first_width, int first_height) {
  if (std::find(seen_ids.begin(), seen_ids.end(), view_id) != seen_ids.end())
    return "view " + std::to_string(view_id) + " was already received";
  if (first_width != 0 && (frame.camera.width != first_width || frame.camera.height != first_height))
    return "frame is " + std::to_string(frame.camera.width) + "x" + std::to_string(frame.camera.height) +
           ", the episode's first view was " + std::to_string(first_width) + "x" + std::to_string(first_height);
  if (std::none_of(frame.depth_m.begin(), frame.depth_m.end(), is_valid_depth)) return "frame has no depth return";
  return {};
}

std::string MappingSession::add_view(std::uint32_t view_id, TrainingFrame frame) {
  if (const std::string e = frame.validate(); !e.empty()) return "invalid frame: " + e;
  const int first_width = frames_.empty() ? 0 : frames_[0].camera.width;
  const int first_height = frames_.empty() ? 0 : frames_[0].camera.height;
  if (std::string why = new_view_refusal(view_id, frame, view_ids_, first_width, first_height); !why.empty()) return why;
  frames_.push_back(std::move(frame));
  view_ids_.push_back(view_id);
  return {};
}

bool MappingSession::ready_to_train() const {
  return static_cast<int>(frames_.size()) >= settings_.min_views && trained_views_ < frames_.size();
}

splat::GaussianMap MappingSession::seed_from_unexplained_pixels(const TrainingFrame& frame) {
  renderer_.render(trainer_->map(), frame.camera, frame.world_T_camera, scratch_);
  TrainingFrame unexplained = frame;
  for (std::size_t i = 0; i < unexplained.depth_m.size(); ++i)
    if (scratch_.alpha[i] >= settings_.seed_alpha_threshold) unexplained.depth_m[i] = 0.0f;
  if (std::none_of(unexplained.depth_m.begin(), unexplained.depth_m.end(), is_valid_depth)) return {};
  return initialize_from_rgbd({unexplained}, settings_.init);
}

splat::FisherDiagonal MappingSession::sum_fisher_over_views(const splat::GaussianMap& map) {
  splat::FisherAccumulator h_d(map.size());
  splat::FisherDiagonal h_v;
  for (const TrainingFrame& f : frames_) {
    renderer_.fisher_means(map, f.camera, f.world_T_camera, settings_.fisher, h_v);
    h_d.add_view(h_v);
  }
  return h_d.total();
}

std::optional<MapVersion> MappingSession::train(const Progress& progress, const std::atomic<bool>* cancel) {
  if (!ready_to_train()) throw std::logic_error("MappingSession::train: no new view to train on");
  MapVersion out;
  if (!trainer_) {
    splat::GaussianMap initial = initialize_from_rgbd(frames_, settings_.init);
    MapTrainerSettings ts = settings_.trainer_settings();
    if (ts.adam.scene_extent_m <= 0.0) ts.adam.scene_extent_m = std::max(0.05, scene_extent_m(initial));
    ts.adam.means_decay_steps = std::max(1, settings_.steps_per_view);
    trainer_.emplace(std::move(initial), ts);
    for (const TrainingFrame& f : frames_) trainer_->add_frame(f);
  } else {
    for (std::size_t v = trained_views_; v < frames_.size(); ++v) {
      const splat::GaussianMap seeds = seed_from_unexplained_pixels(frames_[v]);
      out.seeded_gaussians += seeds.size();
      trainer_->add_gaussians(seeds);
      trainer_->add_frame(frames_[v]);
    }
    trainer_->restart_means_schedule();
  }
  trained_views_ = frames_.size();

  const int total = settings_.steps_per_view;
  double loss = 0.0;
  for (int done = 0; done < total;) {
    if (cancel && cancel->load()) return std::nullopt;
    const int chunk = std::min(settings_.progress_every, total - done);
    loss = trainer_->train(chunk).total;
    done += chunk;
    if (progress) progress(done, total, loss, trainer_->map().size());
  }

  out.version = latest_ ? latest_->version + 1 : 1;
  out.view_ids = view_ids_;
  out.map = trainer_->map();
  out.h_d = sum_fisher_over_views(out.map);
  out.total_steps = trainer_->step_count();
  out.final_loss = total > 0 ? loss : (latest_ ? latest_->final_loss : 0.0);
  out.refine_totals = trainer_->refine_totals();
  latest_ = out;
  return out;
}

}  // namespace agdds::mapping
