#include "view_selection_adapter.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>

#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/map_convert.hpp"
#include "agdds/msg_convert/validate.hpp"
#include "agdds/views/candidate_views.hpp"

namespace agdds::view_selection {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kDefaultCandidates = 192;
constexpr double kDefaultLambda = 1e-4;
constexpr std::uint16_t kRobotInstanceId = 2;  // RgbdFrame.instance_ids: the arm's own body

std::optional<Method> to_method(msg::ViewMethod m) {
  switch (m) {
    case msg::VIEW_INFORMATION_GAIN: return Method::activegrasp;
    case msg::VIEW_FISHER_RF: return Method::fisherrf;
    case msg::VIEW_RANDOM: return Method::random;
    case msg::VIEW_FIXED: return Method::fixed;
    case msg::VIEW_BREYER: return Method::breyer;
  }
  return std::nullopt;
}

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

/// The box of the map's target Gaussians (target probability > 0.5): their means grown by two
/// standard deviations each. nullopt when the map has none.
std::optional<AxisBox> target_box_of(const splat::GaussianMap& map) {
  std::optional<AxisBox> box;
  for (int i = 0; i < map.size(); ++i) {
    if (!(sigmoid(map.target_logits(i)) > 0.5)) continue;
    const Eigen::Vector3d mu = map.means.row(i).cast<double>().transpose();
    const double r = 2.0 * std::exp(static_cast<double>(map.log_scales(i)));
    const Eigen::Vector3d lo = mu.array() - r, hi = mu.array() + r;
    if (!box) {
      box = AxisBox{lo, hi};
    } else {
      box->min_m = box->min_m.cwiseMin(lo);
      box->max_m = box->max_m.cwiseMax(hi);
    }
  }
  return box;
}

std::string version_text(std::uint64_t v) { return "map version " + std::to_string(v); }

std::chrono::milliseconds millis_left(Clock::time_point deadline) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::max(Clock::duration::zero(), deadline - Clock::now()));
}

std::string seconds_text(double s) { return fmt::format("{:g} s", s); }

std::string format_centre(const Eigen::Vector3d& c) {
  std::ostringstream s;
  s.precision(3);
  s << "(" << c.x() << ", " << c.y() << ", " << c.z() << ")";
  return s.str();
}

}  // namespace

ViewSelectionAdapter::ViewSelectionAdapter(dds::ServiceRuntime& runtime, const ViewSelectionServiceConfig& config)
    : config_(config),
      camera_(camera::PinholeCamera::from_horizontal_fov(config.width, config.height, config.hfov_rad)),
      reach_pool_(std::make_unique<splat::ThreadPool>(std::max(1, config.threads))),
      selector_([&] {
        SelectorSettings s;
        s.thread_count = config.threads;
        return s;
      }()),
      maps_(config.maps_per_episode, std::max<std::size_t>(1, config.episodes)) {
  if (const std::string why = camera_.validate(); !why.empty()) throw std::invalid_argument("H_v camera: " + why);
  robot::CameraReachSettings reach;
  reach.max_reach_m = config.max_reach_m;
  for (int t = 0; t < reach_pool_->thread_count(); ++t) reach_.emplace_back(config.urdf_path, reach);
  if (!(config_.wait_s >= 0) || !std::isfinite(config_.wait_s)) throw std::invalid_argument("wait_s must be >= 0");
  spdlog::info("arm {} (camera link {}), H_v at {}x{} with a {:.1f} degree horizontal field of view, {} threads, "
               "inputs awaited up to {} s",
               config_.urdf_path, reach_.front().settings().camera_link, config_.width, config_.height,
               config_.hfov_rad * 180.0 / M_PI, config_.threads, config_.wait_s);
  runtime.describe_with([this] { return describe(); });
  runtime.subscribe<msg::GaussianMap>(dds::topics::gaussian_map(), [this](const msg::GaussianMap& m) {
    if (const std::string why = msg_convert::validate_gaussian_map(m); !why.empty()) {
      spdlog::warn("map v{} of episode '{}' ignored: {}", m.map_version(), m.episode_id().to_string(), why);
      return;
    }
    maps_.add(m);
  });
  runtime.subscribe<msg::FisherDiagonal>(dds::topics::fisher_diagonal(),
                                         [this](const msg::FisherDiagonal& f) { maps_.add(f); });
  runtime.subscribe<msg::EntropyGradient>(dds::topics::entropy_gradient(),
                                          [this](const msg::EntropyGradient& g) { on_gradient(g); });
  runtime.subscribe<msg::RgbdFrame>(dds::topics::rgbd_frames(), [this](const msg::RgbdFrame& f) { on_frame(f); }, 8);
  runtime.subscribe<msg::SceneDescription>(dds::topics::episode_scene(),
                                           [this](const msg::SceneDescription& s) { on_scene(s); });
  runtime.serve<msg::ViewSelectRequest, msg::ViewSelectReply>(
      dds::topics::view_select_request(), dds::topics::view_select_reply(),
      [this](const msg::ViewSelectRequest& r) { return on_select(r); });
}

void ViewSelectionAdapter::on_gradient(const msg::EntropyGradient& g) {
  if (g.reply().status() != msg::STATUS_OK) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string episode = g.episode_id().to_string();
    if (!gradients_.count(episode))
      while (gradients_.size() >= std::max<std::size_t>(1, config_.episodes)) {  // drop the stalest episode
        auto stalest = gradient_order_.begin();
        for (auto e = gradient_order_.begin(); e != gradient_order_.end(); ++e)
          if (e->second < stalest->second) stalest = e;
        gradients_.erase(stalest->first);
        gradient_order_.erase(stalest);
      }
    gradient_order_[episode] = ++gradient_count_;
    auto& versions = gradients_[episode];
    versions[g.map_version()] = g;
    while (versions.size() > std::max<std::size_t>(1, config_.gradients_per_episode)) versions.erase(versions.begin());
  }
  cv_.notify_all();
}

void ViewSelectionAdapter::on_frame(const msg::RgbdFrame& f) {
  if (const std::string why = msg_convert::validate_rgbd_frame(f); !why.empty()) {
    spdlog::warn("frame {} of episode '{}' ignored: {}", f.view_id(), f.episode_id().to_string(), why);
    return;
  }
  DepthView v;
  v.camera = msg_convert::to_camera(f.intrinsics());
  v.world_T_camera = msg_convert::to_pose(f.camera_pose());
  v.depth_m.assign(f.depth_m().begin(), f.depth_m().end());
  // The arm's own body in its camera is no observation of the scene (as mapping treats it).
  if (f.instance_ids().size() == v.depth_m.size())
    for (std::size_t i = 0; i < v.depth_m.size(); ++i)
      if (f.instance_ids()[i] == kRobotInstanceId) v.depth_m[i] = 0.0f;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string episode = f.episode_id().to_string();
    if (episode != views_episode_) {  // a new episode: the previous one's views are done with
      views_.clear();
      views_episode_ = episode;
      // H_v is computed for this service's camera (--hfov-deg): a camera of arm_sim with another
      // field of view would make every candidate's score that of a different image.
      const double frame_hfov = v.camera.horizontal_fov();
      if (std::abs(frame_hfov - config_.hfov_rad) > 0.5 * M_PI / 180.0)
        spdlog::warn("the frames of episode '{}' come from a {:.1f} degree camera, H_v uses {:.1f} degrees: start "
                     "view_selection with --hfov-deg {:.1f} (arm_sim's camera)",
                     episode, frame_hfov * 180.0 / M_PI, config_.hfov_rad * 180.0 / M_PI, frame_hfov * 180.0 / M_PI);
    }
    views_[f.view_id()] = std::move(v);
    while (views_.size() > std::max<std::size_t>(1, config_.max_depth_views)) views_.erase(views_.begin());
  }
  cv_.notify_all();
}

void ViewSelectionAdapter::on_scene(const msg::SceneDescription& s) {
  if (s.reply().status() != msg::STATUS_OK) return;
  const double z = s.table_pose().position().z();
  if (!std::isfinite(z)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  if (table_z_.size() >= 64) table_z_.clear();
  table_z_[s.episode_id().to_string()] = z;
}

nlohmann::json ViewSelectionAdapter::describe() const {
  // Compact: DESCRIBE's info is bounded (2048 characters); at most `episodes` episodes are held.
  nlohmann::json maps = nlohmann::json::object();
  for (const auto& [episode, versions] : maps_.held()) {
    nlohmann::json with_map = nlohmann::json::array(), with_fisher = nlohmann::json::array();
    for (const auto& h : versions) {
      if (h.map) with_map.push_back(h.version);
      if (h.fisher) with_fisher.push_back(h.version);
    }
    maps[episode] = {{"map", with_map}, {"fisher", with_fisher}};
  }
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json gradients = nlohmann::json::object();
  for (const auto& [episode, versions] : gradients_) {
    nlohmann::json list = nlohmann::json::array();
    for (const auto& [v, g] : versions) list.push_back(v);
    gradients[episode] = list;
  }
  std::vector<std::uint32_t> view_ids;
  for (const auto& [id, v] : views_) view_ids.push_back(id);
  return {{"urdf", config_.urdf_path},
          {"camera_link", reach_.front().settings().camera_link},
          {"max_reach_m", config_.max_reach_m},
          {"threads", config_.threads},
          {"hv_camera", {{"width", config_.width}, {"height", config_.height}, {"hfov_rad", config_.hfov_rad}}},
          {"wait_s", config_.wait_s},
          {"default_candidates", kDefaultCandidates},
          {"default_lambda", kDefaultLambda},
          {"max_candidates", config_.max_candidates},
          {"crop_to_gradient_support", selector_.settings().crop_to_gradient_support},
          {"maps", maps},
          {"gradients", gradients},
          {"depth_views", {{"episode", views_episode_}, {"view_ids", view_ids}}},
          {"selections", selections_},
          {"refusals", refusals_},
          {"last_selection", last_selection_}};
}

Expected<msg::ViewSelectReply> ViewSelectionAdapter::on_select(const msg::ViewSelectRequest& req) {
  const auto t_request = Clock::now();
  const auto deadline = t_request + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.wait_s));
  const std::string episode = req.episode_id().to_string();
  const std::uint64_t version = req.map_version();
  auto refuse = [&](Failure f) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++refusals_;
    return f;
  };

  if (episode.empty()) return refuse(Failure::invalid_argument("episode_id is empty"));
  const std::optional<Method> method = to_method(req.method());
  if (!method) return refuse(Failure::invalid_argument("unknown method " + std::to_string(static_cast<int>(req.method()))));

  msg::ViewSelectReply rep;
  rep.episode_id(req.episode_id());
  rep.map_version(version);
  rep.method(req.method());
  rep.best().candidate_index(kNoViewChosen);
  rep.best().camera_pose(msg_convert::to_msg(geometry::Pose::Identity()));
  rep.best().score(0.0);

  if (*method == Method::fixed) {  // no active view: nothing to wait for, nothing to score
    rep.compute_time_s(std::chrono::duration<double>(Clock::now() - t_request).count());
    spdlog::info("episode '{}' map v{}: fixed, no view chosen", episode, version);
    return rep;
  }

  SelectionInput in;
  in.method = *method;
  in.target_centre = msg_convert::to_eigen(req.target_center());
  if (!in.target_centre.allFinite())
    return refuse(Failure::invalid_argument("target_center " + format_centre(in.target_centre) + " is not finite"));
  in.lambda = req.lambda() == 0.0 ? kDefaultLambda : req.lambda();
  if (!(in.lambda > 0) || !std::isfinite(in.lambda))
    return refuse(Failure::invalid_argument("lambda must be > 0 (0 = the default 1e-4), got " + fmt::format("{:g}", req.lambda())));
  const std::uint32_t count = req.max_candidates() == 0 ? kDefaultCandidates : req.max_candidates();
  if (count > config_.max_candidates)
    return refuse(Failure::invalid_argument("max_candidates must be at most " + std::to_string(config_.max_candidates) +
                                            " (0 = the default 192), got " + std::to_string(count)));
  in.candidate_count = static_cast<int>(count);
  in.seed = req.seed();
  in.camera = camera_;

  // The inputs of the method, awaited up to the deadline (they may still be on their way).
  std::optional<msg_convert::MapVersion> mv;
  splat::GaussianMap map;
  splat::FisherDiagonal h_d;
  MeanRows gradient;
  std::vector<DepthView> views;
  const bool needs_map = *method != Method::random;
  const bool needs_hd = *method == Method::activegrasp || *method == Method::fisherrf;
  if (needs_map) {
    const msg_convert::VersionLookup lookup = maps_.find_or_wait(episode, version, millis_left(deadline));
    if (!lookup.found) return refuse(Failure::not_found(lookup.reason(episode, version, config_.wait_s, config_.maps_per_episode)));
    mv = lookup.found;
    map = msg_convert::to_splat_map(mv->map);  // validated on arrival
  }
  if (needs_hd) {
    if (!mv->fisher) mv->fisher = maps_.wait_fisher(episode, version, millis_left(deadline));
    if (!mv->fisher)
      return refuse(Failure::not_found("the FisherDiagonal (H_D) of " + version_text(version) + " of episode '" +
                                       episode + "' did not arrive within " + seconds_text(config_.wait_s)));
    const msg::FisherDiagonal& f = *mv->fisher;
    if (f.num_gaussians() != static_cast<std::uint32_t>(map.size()) || f.h_means().size() != 3u * map.size())
      return refuse(Failure::invalid_argument("the FisherDiagonal of " + version_text(version) + " has " +
                                              std::to_string(f.num_gaussians()) + " Gaussians and " +
                                              std::to_string(f.h_means().size()) + " values, the map has " +
                                              std::to_string(map.size()) + " Gaussians"));
    h_d.set_zero(map.size());
    for (int i = 0; i < map.size(); ++i)
      for (int c = 0; c < 3; ++c) h_d.means(i, c) = f.h_means()[3 * i + c];
    in.h_d = &h_d;
  }
  if (*method == Method::activegrasp) {
    std::optional<msg::EntropyGradient> g;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait_until(lock, deadline, [&] {
        const auto e = gradients_.find(episode);
        if (e == gradients_.end()) return false;
        const auto v = e->second.find(version);
        if (v == e->second.end()) return false;
        g = v->second;
        return true;
      });
    }
    if (!g)
      return refuse(Failure::failed_precondition(
          "no entropy gradient of " + version_text(version) + " of episode '" + episode + "' arrived within " +
          seconds_text(config_.wait_s) +
          ": request grasps from the inference service with with_entropy_gradient = true for that version first"));
    if (g->num_gaussians() != static_cast<std::uint32_t>(map.size()))
      return refuse(Failure::invalid_argument("the entropy gradient of " + version_text(version) + " is for " +
                                              std::to_string(g->num_gaussians()) + " Gaussians, the map has " +
                                              std::to_string(map.size())));
    if (const std::string why = scatter_entropy_gradient(map.size(), g->indices(), g->grad_means(), gradient);
        !why.empty())
      return refuse(Failure::invalid_argument("the entropy gradient of " + version_text(version) + ": " + why));
    in.entropy_gradient = &gradient;
  }
  if (*method == Method::breyer) {
    in.target_box = target_box_of(map);
    if (!in.target_box)
      return refuse(Failure::failed_precondition(version_text(version) + " of episode '" + episode +
                                                 "' has no target Gaussians (target probability > 0.5): breyer needs "
                                                 "the target's box"));
    const std::set<std::uint32_t> wanted(mv->map.view_ids().begin(), mv->map.view_ids().end());
    {
      std::unique_lock<std::mutex> lock(mutex_);
      auto have_all = [&] {
        if (views_episode_ != episode) return false;
        for (std::uint32_t id : wanted)
          if (!views_.count(id)) return false;
        return true;
      };
      cv_.wait_until(lock, deadline, have_all);
      if (views_episode_ == episode)
        for (std::uint32_t id : wanted)
          if (const auto it = views_.find(id); it != views_.end()) views.push_back(it->second);
    }
    if (views.empty())
      return refuse(Failure::failed_precondition("no depth frame of the views of " + version_text(version) +
                                                 " of episode '" + episode + "' (" + std::to_string(wanted.size()) +
                                                 " view ids) received: breyer fuses the views taken"));
    in.views_taken = &views;
  }
  in.map = needs_map ? &map : nullptr;
  if (const std::string why = input_refusal(in); !why.empty()) return refuse(Failure::invalid_argument(why));

  double table_z = 0.0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const auto it = table_z_.find(episode); it != table_z_.end()) table_z = it->second;
  }
  for (auto& r : reach_) r.set_table_z(table_z);

  // The candidates (select()'s own sampling) and their reachability, checked in parallel: the IK
  // of a pose the arm cannot take tries every seed (~60 ms), of a reachable one ~2 ms.
  const auto t_inputs = Clock::now();
  std::mt19937 rng(in.seed);
  const std::vector<geometry::Pose> poses = views::sample_candidate_views(in.target_centre, in.candidate_count, rng);
  std::vector<std::string> reasons(poses.size());
  reach_pool_->parallel_for(static_cast<int>(poses.size()), [&](int i, int thread) {
    try {
      reasons[i] = reach_[thread].reason(poses[i]);
    } catch (const std::exception& e) {
      reasons[i] = std::string("reachability check failed: ") + e.what();
    }
  });
  const double reach_s = std::chrono::duration<double>(Clock::now() - t_inputs).count();
  // The selector asks for each candidate once, in order, on this thread.
  std::size_t next = 0;
  in.reachable = [&](const geometry::Pose& p) {
    if (next < poses.size() && poses[next].matrix() == p.matrix()) return reasons[next++];
    return reach_.front().reason(p);
  };
  const SelectionResult r = selector_.select_among(in, poses);
  const double compute_s = std::chrono::duration<double>(Clock::now() - t_inputs).count();
  const double waited_s = std::chrono::duration<double>(t_inputs - t_request).count();
  if (!r.ok()) {
    if (!r.candidates.empty() && r.reachable_count == 0) {
      std::string why = r.failure + " around " + format_centre(in.target_centre) + ":";
      for (const auto& [reason, n] : r.unreachable_reasons) why += " " + std::to_string(n) + " x " + reason + ";";
      why.pop_back();
      return refuse(Failure::unreachable(why));
    }
    return refuse(Failure{msg::STATUS_INTERNAL, r.failure});
  }

  for (const CandidateScore& c : r.candidates) {
    msg::ViewCandidate m;
    m.camera_pose(msg_convert::to_msg(c.world_T_camera));
    m.reachable(c.reachable);
    m.score(c.score);
    rep.candidates().push_back(m);
  }
  rep.best().candidate_index(static_cast<std::uint32_t>(r.chosen_index));
  rep.best().camera_pose(msg_convert::to_msg(r.chosen_world_T_camera));
  rep.best().score(r.chosen_score);
  rep.compute_time_s(compute_s);
  spdlog::info("episode '{}' map v{}: {} chose candidate {} of {} ({} reachable), score {:.6g}, {:.3f} s "
               "(reachability {:.3f} s, scoring {:.3f} s; inputs awaited {:.3f} s)",
               episode, version, method_name(*method), r.chosen_index, r.candidates.size(), r.reachable_count,
               r.chosen_score, compute_s, reach_s, r.scoring_seconds, waited_s);
  std::lock_guard<std::mutex> lock(mutex_);
  ++selections_;
  last_selection_ = {{"episode", episode},
                     {"map_version", version},
                     {"method", method_name(*method)},
                     {"candidates", r.candidates.size()},
                     {"reachable", r.reachable_count},
                     {"chosen_index", r.chosen_index},
                     {"score", r.chosen_score},
                     {"compute_s", compute_s},
                     {"reachability_s", reach_s},
                     {"scoring_s", r.scoring_seconds},
                     {"waited_s", waited_s}};
  return rep;
}

}  // namespace agdds::view_selection
