#include "mapping_adapter.hpp"

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>

#include "agdds/dds/time.hpp"
#include "agdds/msg_convert/map_convert.hpp"
#include "agdds/splat/ply_io.hpp"
#include "agdds/frames/map_pictures.hpp"

namespace agdds::mapping {
namespace {

msg::Header world_header() {
  msg::Header h;
  h.stamp(dds::now_stamp());
  h.frame_id("world");
  return h;
}

}  // namespace

MappingAdapter::MappingAdapter(dds::ServiceRuntime& runtime, MappingServiceConfig config)
    : runtime_(runtime),
      config_((config.session.validate().empty() ? std::move(config)
                                                 : throw std::invalid_argument("mapping: " + config.session.validate()))),
      map_writer_(runtime.node(), dds::topics::gaussian_map()),
      fisher_writer_(runtime.node(), dds::topics::fisher_diagonal()),
      progress_writer_(runtime.node(), dds::topics::mapping_progress()),
      status_writer_(runtime.node(), dds::topics::frame_status()),
      held_(kHoldUnknownEpisode, 8, [this](msg::RgbdFrame f) { refuse_held_frame(f); }) {
  if (!config_.export_dir.empty()) std::filesystem::create_directories(config_.export_dir);
  runtime.describe_with([this] { return describe(); });
  worker_ = &runtime.start_worker<TrainRequest>(
      [this](const TrainRequest& r, const std::atomic<bool>& cancelled) { train(r, cancelled); },
      [](const TrainRequest& running, const TrainRequest& newer) {
        return newer.episode_generation != running.episode_generation;
      });
  runtime.subscribe<msg::SceneDescription>(dds::topics::episode_scene(),
                                           [this](const msg::SceneDescription& s) { on_scene(s); });
  runtime.subscribe<msg::RgbdFrame>(dds::topics::rgbd_frames(), [this](const msg::RgbdFrame& f) { on_frame(f); });
}

bool MappingAdapter::hold_if_episode_unknown(const msg::RgbdFrame& frame) {
  const std::string episode = frame.episode_id().to_string();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (episode.empty() || episode == episode_id_ || episodes_.is_past(episode) || !held_.hold(frame)) return false;
  }
  spdlog::info("mapping: view {} of episode '{}' held until its scene arrives (up to {} ms)", frame.view_id(), episode,
               kHoldUnknownEpisode.count());
  return true;
}

void MappingAdapter::refuse_held_frame(const msg::RgbdFrame& frame) {
  std::string current;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current = episode_id_;
  }
  const std::string episode = frame.episode_id().to_string();
  publish_frame_status(episode, frame.view_id(),
                       current.empty() ? "no scene yet: frames are accepted after arm_sim described a scene"
                                       : "unknown episode '" + episode + "' (current episode: '" + current + "')");
}

nlohmann::json MappingAdapter::describe() const {
  std::lock_guard<std::mutex> lock(mutex_);
  const MappingSettings& s = config_.session;
  return nlohmann::json{{"episode_id", episode_id_},
                        {"accepted_views", accepted_views_.size()},
                        {"queued_views", queue_.size()},
                        {"trained_views", trained_views_},
                        {"map_version", latest_version_},
                        {"num_gaussians", latest_gaussians_},
                        {"settings",
                         {{"min_views", s.min_views},
                          {"steps_per_view", s.steps_per_view},
                          {"downsample", config_.conversion.downsample},
                          {"threads", s.trainer.thread_count},
                          {"voxel_size_m", s.init.voxel_size_m},
                          {"seed", s.trainer.seed}}}};
}

void MappingAdapter::on_scene(const msg::SceneDescription& scene) {
  if (!episodes_.update(scene)) return;  // no scene was made, or the episode is known already
  std::uint64_t generation;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    episode_id_ = scene.episode_id().to_string();
    ++episode_generation_;
    accepted_views_.clear();
    first_width_ = first_height_ = 0;
    queue_.clear();
    generation = episode_generation_;
  }
  spdlog::info("mapping: new episode '{}' (scene seed {}, {} objects): map reset", scene.episode_id().to_string(), scene.seed(),
               scene.objects().size());
  worker_->submit({generation});  // a run of the previous episode stops at its next progress point
  // Frames of this episode that came before its scene: taken now, in arrival order.
  std::vector<msg::RgbdFrame> released;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    released = held_.take_if([&](const msg::RgbdFrame& f) { return f.episode_id().to_string() == episode_id_; });
  }
  for (const msg::RgbdFrame& f : released) on_frame(f);
}

void MappingAdapter::publish_frame_status(const std::string& episode_id, std::uint32_t view_id,
                                          const std::string& rejection) {
  msg::FrameStatus st;
  st.header(world_header());
  st.episode_id(episode_id.substr(0, 64));
  st.view_id(view_id);
  st.accepted(rejection.empty());
  st.reason(dds::fit_reason(rejection));
  status_writer_.write(st);
  if (!rejection.empty()) {
    spdlog::warn("mapping: frame {} of episode '{}' rejected: {}", view_id, episode_id, rejection);
    runtime_.record_error("frame " + std::to_string(view_id) + " rejected: " + rejection);
  }
}

void MappingAdapter::on_frame(const msg::RgbdFrame& m) {
  if (hold_if_episode_unknown(m)) return;
  const std::string frame_episode = m.episode_id().to_string();
  std::string rejection;
  std::uint64_t generation = 0;
  std::optional<QueuedView> view;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    const std::string current = episode_id_;
    lock.unlock();  // conversion runs without the lock
    if (current.empty()) {
      rejection = "no scene yet: frames are accepted after arm_sim described a scene";
    } else if (frame_episode != current) {
      rejection = "unknown episode '" + frame_episode + "' (current episode: '" + current + "')";
    } else {
      Expected<TrainingFrame> converted = msg_convert::to_training_frame(m, config_.conversion);
      if (!converted) {
        rejection = converted.failure().reason;
      } else {
        view = QueuedView{0, m.view_id(), std::move(converted).value()};
      }
    }
    lock.lock();
    if (view && frame_episode != episode_id_) {
      rejection = "unknown episode '" + frame_episode + "' (the episode changed while the frame was converted)";
      view.reset();
    }
    if (view) {
      const TrainingFrame& f = view->frame;
      rejection = new_view_refusal(m.view_id(), f, accepted_views_, first_width_, first_height_);
      if (rejection.empty()) {
        if (first_width_ == 0) {
          first_width_ = f.camera.width;
          first_height_ = f.camera.height;
        }
        accepted_views_.push_back(m.view_id());
        view->episode_generation = generation = episode_generation_;
        queue_.push_back(std::move(*view));
      }
    }
  }
  publish_frame_status(frame_episode, m.view_id(), rejection);
  if (rejection.empty()) {
    spdlog::info("mapping: accepted view {} of episode '{}'", m.view_id(), frame_episode);
    worker_->submit({generation});
  }
}

void MappingAdapter::train(const TrainRequest& request, const std::atomic<bool>& cancelled) {
  std::vector<QueuedView> batch;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (request.episode_generation != episode_generation_) return;  // a newer scene came meanwhile
    if (session_generation_ != episode_generation_ || session_broken_) {
      if (session_generation_ != episode_generation_) {
        latest_version_ = 0;
        latest_gaussians_ = 0;
        trained_views_ = 0;
      }
      session_generation_ = episode_generation_;
      session_episode_ = episode_id_;
      session_ = std::make_unique<MappingSession>(session_episode_, config_.session);
      session_broken_ = false;
    }
    while (!queue_.empty()) {
      if (queue_.front().episode_generation == session_generation_) batch.push_back(std::move(queue_.front()));
      queue_.pop_front();
    }
  }
  for (QueuedView& v : batch) {
    const std::string why = session_->add_view(v.view_id, std::move(v.frame));
    // on_frame applied new_view_refusal already, so a refusal here is a bug: say so.
    if (!why.empty()) publish_frame_status(session_episode_, v.view_id, "internal: " + why);
  }
  if (!session_->ready_to_train()) return;

  const std::uint64_t producing = (session_->latest() ? session_->latest()->version : 0) + 1;
  session_broken_ = true;  // until train() returns: a throw (caught by the kit) leaves a fresh session for the next run
  const std::optional<MapVersion> version = session_->train(
      [&](int step, int total, double loss, int n) {
        msg::MappingProgress p;
        p.header(world_header());
        p.episode_id(session_episode_);
        p.map_version(producing);
        p.step(static_cast<std::uint32_t>(step));
        p.total_steps(static_cast<std::uint32_t>(total));
        p.loss(static_cast<float>(loss));
        p.num_gaussians(static_cast<std::uint32_t>(n));
        progress_writer_.write(p);
        if (step % 250 == 0 || step == total)
          spdlog::info("mapping: episode '{}' map v{}: step {}/{} loss {:.4f} Gaussians {}", session_episode_,
                       producing, step, total, loss, n);
      },
      &cancelled);
  session_broken_ = false;
  if (!version) {
    // The worker cancels a run for one of two reasons; say which one happened.
    std::string newer_episode;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (episode_generation_ != request.episode_generation) newer_episode = episode_id_;
    }
    if (!newer_episode.empty())
      spdlog::info("mapping: training run of episode '{}' cancelled: a new scene (episode '{}') replaced it", session_episode_,
                   newer_episode);
    else
      spdlog::info("mapping: training run of episode '{}' cancelled: the service is shutting down", session_episode_);
    return;
  }
  // The picture first, so a reader that sees version N finds its picture on disk.
  if (!config_.export_dir.empty()) export_version(*version, *session_);
  publish_version(*version, session_episode_);
  std::lock_guard<std::mutex> lock(mutex_);
  latest_version_ = version->version;
  latest_gaussians_ = version->map.size();
  trained_views_ = static_cast<int>(version->view_ids.size());
}

void MappingAdapter::publish_version(const MapVersion& v, const std::string& episode_id) {
  msg::GaussianMap m;
  m.header(world_header());
  m.episode_id(episode_id);
  m.map_version(v.version);
  m.view_ids(v.view_ids);
  m.training_steps(static_cast<std::uint32_t>(v.total_steps));
  m.final_loss(static_cast<float>(v.final_loss));
  msg_convert::fill_map_arrays(v.map, m);
  msg::FisherDiagonal f;
  f.header(m.header());
  f.episode_id(episode_id);
  f.map_version(v.version);
  f.num_gaussians(static_cast<std::uint32_t>(v.map.size()));
  f.view_ids(v.view_ids);
  f.h_means().resize(static_cast<std::size_t>(3 * v.h_d.size()));
  for (Eigen::Index i = 0; i < v.h_d.means.size(); ++i) f.h_means()[static_cast<std::size_t>(i)] = static_cast<float>(v.h_d.means.data()[i]);
  // Fisher first: a reader that sees map version N can then rely on H_D of version N being there.
  fisher_writer_.write(f);
  map_writer_.write(m);
  spdlog::info("mapping: published map v{} of episode '{}': {} Gaussians, {} views, {} steps, loss {:.4f}, "
               "{} seeded, {} pruned, {} duplicated so far",
               v.version, episode_id, v.map.size(), v.view_ids.size(), v.total_steps, v.final_loss, v.seeded_gaussians,
               v.refine_totals.pruned, v.refine_totals.duplicated);
}

void MappingAdapter::export_version(const MapVersion& v, const MappingSession& session) {
  try {
    splat::SplatRenderer renderer(splat::RenderSettings{config_.session.trainer.thread_count});
    splat::RenderImages img;
    std::vector<image_io::RgbImage> rows;
    for (std::size_t i = 0; i < session.frames().size(); ++i) {
      const TrainingFrame& f = session.frames()[i];
      renderer.render(v.map, f.camera, f.world_T_camera, img);
      rows.push_back(frames::camera_vs_map_row(f, img, "view " + std::to_string(session.view_ids()[i])));
    }
    // Named by episode and version; an id given again (--episode-id) never overwrites an earlier
    // export: the next free "-2", "-3", ... suffix, said in the log.
    const std::string first = config_.export_dir + "/" + session.episode_id() + "_map_v" + std::to_string(v.version);
    std::string base = first;
    for (int k = 2; std::filesystem::exists(base + ".ply") || std::filesystem::exists(base + ".png"); ++k)
      base = first + "-" + std::to_string(k);
    if (base != first) spdlog::warn("mapping: {}.ply exists (episode id used before): writing {}.ply", first, base);
    image_io::write_png(base + ".png", image_io::vstack(rows));
    splat::write_3dgs_ply(base + ".ply", v.map);
    spdlog::info("mapping: wrote {}.png and {}.ply", base, base);
  } catch (const std::exception& e) {
    spdlog::error("mapping: export of map v{} failed: {}", v.version, e.what());
    runtime_.record_error(std::string("export failed: ") + e.what());
  }
}

}  // namespace agdds::mapping
