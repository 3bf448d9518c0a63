#include "episode_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "agdds/dds/time.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/views/candidate_views.hpp"
#include "episode_pictures.hpp"

namespace agdds::orchestrator {
namespace {

using Clock = std::chrono::steady_clock;
using json = nlohmann::json;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

msg::SceneKind scene_kind(const std::string& k) {
  if (k == "packed") return msg::SCENE_PACKED;
  if (k == "single") return msg::SCENE_SINGLE;
  return msg::SCENE_PILE;
}

msg::ViewMethod view_method(const std::string& m) {
  if (m == "fisherrf") return msg::VIEW_FISHER_RF;
  if (m == "breyer") return msg::VIEW_BREYER;
  if (m == "random") return msg::VIEW_RANDOM;
  if (m == "fixed") return msg::VIEW_FIXED;
  return msg::VIEW_INFORMATION_GAIN;
}

double round_to(double v, double unit) { return std::round(v / unit) * unit; }

// Progress lines on stdout and on the episode progress topic.
class Progress {
 public:
  Progress(dds::Node& node, const EpisodeOptions& o) : writer_(node, dds::topics::episode_progress()), o_(o) {}
  void operator()(msg::EpisodePhase phase, std::uint32_t views, const std::string& text) {
    std::printf("[%s] %6.1f s  %s\n", o_.episode_id.c_str(), since(t0_), text.c_str());
    std::fflush(stdout);
    msg::EpisodeProgress p;
    p.header().stamp(dds::now_stamp());
    p.episode_id(o_.episode_id);
    p.phase(phase);
    p.views_captured(views);
    p.views_planned(static_cast<std::uint32_t>(o_.fixed_views + (o_.method == "fixed" ? 0 : o_.active_views)));
    p.elapsed_s(since(t0_));
    p.message(text.substr(0, 255));
    writer_.write(p);
  }
  double elapsed() const { return since(t0_); }

 private:
  dds::Writer<msg::EpisodeProgress> writer_;
  const EpisodeOptions& o_;
  Clock::time_point t0_ = Clock::now();
};

// The episode's state while it runs: what every phase reads and adds to.
struct Episode {
  const EpisodeOptions& o;
  EpisodeServices& s;
  Progress& progress;
  EpisodeRecord& rec;
  EpisodePictures pictures;
  Eigen::Vector3d target = Eigen::Vector3d(0.5, 0, 0);
  std::vector<CapturedView> views;
  std::optional<msg_convert::MapVersion> map;

  std::uint32_t n() const { return static_cast<std::uint32_t>(views.size()); }
  std::vector<std::uint32_t> view_ids() const {
    std::vector<std::uint32_t> ids;
    for (const auto& v : views) ids.push_back(v.frame.view_id());
    return ids;
  }
  Expected<void> fail(const std::string& phase, const Failure& f) {
    if (!rec.failed_phase.empty()) return f;  // a phase's own failure, passed up by its caller
    rec.failed_phase = phase;
    rec.failure = f.reason;
    rec.interrupted = service_clients::is_interrupted(f) || dds::shutdown_requested();
    progress(msg::PHASE_ABORTED, n(), phase + " failed: " + f.reason);
    return f;
  }
};

Expected<void> reset_scene(Episode& e) {
  const auto t = Clock::now();
  msg::SceneResetRequest reset;
  reset.episode_id(e.o.episode_id);
  reset.kind(scene_kind(e.o.scene_kind));
  reset.seed(e.o.seed);
  reset.num_objects(e.o.num_objects);
  reset.target_object_id(-1);
  e.progress(msg::PHASE_SCENE_RESET, 0,
             "scene reset: " + e.o.scene_kind + ", seed " + std::to_string(e.o.seed) + ", " +
                 std::to_string(e.o.num_objects) + " objects (settling in Simbody)");
  Expected<msg::SceneDescription> d = e.s.reset_scene(reset);
  e.rec.times.scene_reset_s += since(t);
  if (!d) return e.fail("scene", d.failure());
  json objects = json::array();
  std::string target_family;
  for (const auto& ob : d->objects()) {
    const Eigen::Vector3d p = msg_convert::to_eigen(ob.pose().position());
    objects.push_back({{"id", ob.object_id()}, {"family", ob.shape_family().to_string()},
                       {"position_m", {p.x(), p.y(), p.z()}}, {"mass_kg", ob.mass_kg()}});
    if (ob.object_id() == d->target_object_id()) {
      e.target = p + Eigen::Vector3d(0, 0, 0.5 * ob.extent_m().z());
      target_family = ob.shape_family().to_string();
    }
  }
  char hash[32];
  std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(d->scene_hash()));
  json& scene = e.rec.report["scene"];
  scene["objects"] = objects;
  scene["target_object_id"] = d->target_object_id();
  scene["target_family"] = target_family;
  scene["target_centre_m"] = {e.target.x(), e.target.y(), e.target.z()};
  scene["hash"] = hash;
  e.progress(msg::PHASE_SCENE_RESET, 0,
             "scene ready: " + std::to_string(d->objects().size()) + " objects, target " +
                 std::to_string(d->target_object_id()) + " (" + target_family + "), hash " + hash);
  return {};
}

// Moves, captures, records the view (how it was chosen in `how`) and draws it.
Expected<void> capture_view(Episode& e, const geometry::Pose& world_T_camera, const json& how) {
  const std::uint32_t id = e.n();
  e.progress(msg::PHASE_CAPTURE, e.n(), "view " + std::to_string(id) + ": moving the camera");
  Expected<CapturedView> v = e.s.capture(e.o.episode_id, id, msg_convert::to_msg(world_T_camera));
  if (!v) return v.failure();
  e.rec.times.camera_moves_s += v->wall_s;
  e.rec.times.arm_motion_sim_s += v->move.motion_time_s();
  const msg::RgbdFrame& f = v->frame;
  std::size_t valid = 0, target_px = 0;
  for (std::size_t i = 0; i < f.depth_m().size(); ++i) {
    valid += f.depth_m()[i] > 0;
    target_px += f.target_mask()[i] != 0;
  }
  const double pixels = std::max<double>(1, f.depth_m().size());
  const Eigen::Vector3d p = msg_convert::to_eigen(v->move.achieved_camera_pose().position());
  json view = how;
  view.update({{"view_id", id},
               {"camera_position_m", {p.x(), p.y(), p.z()}},
               {"position_error_m", v->move.position_error_m()},
               {"arm_motion_s", v->move.motion_time_s()},
               {"valid_depth_ratio", valid / pixels},
               {"target_pixels", target_px},
               {"time_s", v->wall_s}});
  e.rec.report["views"].push_back(view);
  e.pictures.add_view(f);
  char line[200];
  std::snprintf(line, sizeof(line), "view %u captured: %.0f%% valid depth, %zu target pixels (arm moved %.1f s simulated; %.1f s)",
                id, 100.0 * valid / pixels, target_px, v->move.motion_time_s(), v->wall_s);
  e.progress(msg::PHASE_CAPTURE, e.n() + 1, line);
  e.views.push_back(std::move(*v));
  return {};
}

Expected<void> map_views(Episode& e) {
  const auto t = Clock::now();
  const std::vector<std::uint32_t> ids = e.view_ids();
  e.progress(msg::PHASE_MAPPING, e.n(), "mapping: waiting for the map of views " + json(ids).dump());
  Expected<msg_convert::MapVersion> m =
      e.s.wait_for_map(e.o.episode_id, ids, [&](const std::string& line) { e.progress(msg::PHASE_MAPPING, e.n(), line); });
  e.rec.times.mapping_s += since(t);
  if (!m) return m.failure();
  e.map = std::move(*m);
  const msg::GaussianMap& map = e.map->map;
  double h_sum = 0;
  for (float h : e.map->fisher->h_means()) h_sum += h;
  const json psnr = e.pictures.add_map(map, e.views);
  e.rec.report["maps"].push_back({{"version", map.map_version()},
                                  {"view_ids", map.view_ids()},
                                  {"num_gaussians", map.num_gaussians()},
                                  {"training_steps", map.training_steps()},
                                  {"final_loss", map.final_loss()},
                                  {"h_d_sum", h_sum},
                                  {"psnr_at_views_db", psnr},
                                  {"picture", "map_v" + std::to_string(map.map_version()) + ".png"},
                                  {"time_s", since(t)}});
  char line[200];
  std::snprintf(line, sizeof(line), "mapping: map v%llu of %u views: %u Gaussians, %u steps, PSNR at the views %s dB (%.1f s)",
                static_cast<unsigned long long>(map.map_version()), e.n(), map.num_gaussians(), map.training_steps(),
                psnr.dump().c_str(), since(t));
  e.progress(msg::PHASE_MAPPING, e.n(), line);
  return {};
}

Expected<msg::GraspSet> sample_grasps(Episode& e, std::uint32_t count, std::uint32_t steps, std::uint32_t fit_steps,
                                      bool gradient, std::uint32_t seed) {
  const auto t = Clock::now();
  msg::GraspSampleRequest r;
  r.episode_id(e.o.episode_id);
  r.map_version(e.map->map.map_version());
  r.num_grasps(count);
  r.langevin_steps(steps);
  r.fit_steps(fit_steps);
  r.seed(seed);
  r.with_entropy_gradient(gradient);
  e.progress(msg::PHASE_GRASP_SAMPLING, e.n(),
             "inference: " + std::to_string(count) + " grasps by Langevin (T = " + std::to_string(steps) + ", T_fit = " +
                 std::to_string(fit_steps) + ")" + (gradient ? " with the entropy gradient" : "") + " on map v" +
                 std::to_string(e.map->map.map_version()));
  Expected<msg::GraspSet> g = e.s.sample_grasps(r);
  e.rec.times.inference_s += since(t);
  if (!g) return g;
  e.rec.grasp_model = g->grasp_model().to_string();
  char line[200];
  std::snprintf(line, sizeof(line), "inference: %zu grasps, best p_S %.3f, mean entropy %.4f nats (%.1f s, %.1f s in the service)",
                g->grasps().size(), g->grasps().empty() ? 0.0 : g->grasps().front().p_success(), g->mean_entropy(),
                since(t), g->compute_s());
  e.progress(msg::PHASE_GRASP_SAMPLING, e.n(), line);
  return g;
}

// One active step: (grasps with the entropy gradient,) the next view, its capture and the new map.
Expected<void> active_step(Episode& e, int step) {
  json rec_step{{"step", step}};
  const std::uint32_t seed = e.o.seed * 1000u + 10u * static_cast<std::uint32_t>(step);
  if (e.o.method == "activegrasp") {
    Expected<msg::GraspSet> g = sample_grasps(e, e.o.ig_grasps, e.o.ig_steps, e.o.ig_fit_steps, true, seed);
    if (!g) return g.failure();
    rec_step["mean_entropy"] = g->mean_entropy();
    rec_step["inference_compute_s"] = g->compute_s();
  }
  const auto t = Clock::now();
  msg::ViewSelectRequest r;
  r.episode_id(e.o.episode_id);
  r.map_version(e.map->map.map_version());
  r.method(view_method(e.o.method));
  r.max_candidates(e.o.candidates);
  r.seed(seed + 1);
  r.target_center(msg_convert::to_msg(e.target));
  r.lambda(e.o.lambda);
  e.progress(msg::PHASE_VIEW_SELECTION, e.n(),
             "view selection: " + e.o.method + " over " + std::to_string(e.o.candidates) + " candidates on map v" +
                 std::to_string(e.map->map.map_version()));
  Expected<msg::ViewSelectReply> sel = e.s.select_view(r);
  e.rec.times.view_selection_s += since(t);
  if (!sel) return sel.failure();
  if (sel->best().candidate_index() >= sel->candidates().size())
    return Failure{msg::STATUS_INTERNAL, "view_selection chose no view for method " + e.o.method};
  int reachable = 0;
  for (const auto& c : sel->candidates()) reachable += c.reachable();
  char line[200];
  std::snprintf(line, sizeof(line), "view selection: candidate %u of %zu (%d reachable), score %.4g (%.2f s, %.2f s in the service)",
                sel->best().candidate_index(), sel->candidates().size(), reachable, sel->best().score(), since(t),
                sel->compute_time_s());
  e.progress(msg::PHASE_VIEW_SELECTION, e.n(), line);
  rec_step.update({{"candidates", sel->candidates().size()},
                   {"reachable", reachable},
                   {"chosen_index", sel->best().candidate_index()},
                   {"chosen_score", sel->best().score()},
                   {"view_selection_compute_s", sel->compute_time_s()},
                   {"picture", "candidates_step" + std::to_string(step) + ".png"}});
  e.pictures.add_candidates(step, e.map->map, e.target, *sel, e.views);

  // The best reachable candidates in score order: arm_sim also checks the path, which may be blocked.
  std::vector<std::uint32_t> order;
  for (std::uint32_t i = 0; i < sel->candidates().size(); ++i)
    if (sel->candidates()[i].reachable()) order.push_back(i);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return sel->candidates()[a].score() > sel->candidates()[b].score();
  });
  order.erase(std::remove(order.begin(), order.end(), sel->best().candidate_index()), order.end());
  order.insert(order.begin(), sel->best().candidate_index());
  Failure last{msg::STATUS_UNREACHABLE, "no candidate"};
  for (std::size_t k = 0; k < order.size() && k < static_cast<std::size_t>(std::max(1, e.o.view_retries)); ++k) {
    const auto& c = sel->candidates()[order[k]];
    Expected<void> got = capture_view(e, msg_convert::to_pose(c.camera_pose()),
                                      {{"kind", "active"}, {"method", e.o.method}, {"step", step},
                                       {"candidate_index", order[k]}, {"score", c.score()}, {"rank", k}});
    if (got) {
      rec_step["captured_rank"] = k;
      e.rec.report["active_steps"].push_back(rec_step);
      Expected<void> mapped = map_views(e);
      return mapped;
    }
    last = got.failure();
    if (last.status != msg::STATUS_UNREACHABLE) return last;
    e.progress(msg::PHASE_CAPTURE, e.n(), "candidate " + std::to_string(order[k]) + " not reached: " + last.reason);
  }
  return last.within("no chosen view could be reached: ");
}

Expected<void> execute(Episode& e) {
  Expected<msg::GraspSet> g =
      sample_grasps(e, e.o.exec_grasps, e.o.exec_steps, e.o.exec_fit_steps, false, e.o.seed * 1000u + 999u);
  if (!g) return g.failure();
  e.rec.mean_entropy_final = g->mean_entropy();
  e.pictures.add_grasps(*g, e.map->map, e.views.back().frame);
  const auto t = Clock::now();
  msg::GraspExecuteRequest r;
  r.episode_id(e.o.episode_id);
  int too_narrow = 0;
  r.candidates(grasps_to_execute(g->grasps(), e.o.execute_top, e.o.min_grasp_width_m, &too_narrow));
  if (too_narrow > 0)
    e.progress(msg::PHASE_GRASP_EXECUTION, e.n(),
               "grasp execution: " + std::to_string(too_narrow) + " grasp(s) narrower than " +
                   std::to_string(e.o.min_grasp_width_m * 1000).substr(0, 4) + " mm passed over (no target between the fingers)");
  if (r.candidates().empty()) {  // every sample is too narrow: the arm still tries the best, so the episode has an outcome
    e.progress(msg::PHASE_GRASP_EXECUTION, e.n(), "grasp execution: no grasp is wide enough; sending the best anyway");
    int none = 0;
    r.candidates(grasps_to_execute(g->grasps(), e.o.execute_top, 0.0, &none));
  }
  e.progress(msg::PHASE_GRASP_EXECUTION, e.n(),
             "grasp execution: the first the arm can reach of the " + std::to_string(r.candidates().size()) +
                 " best grasps (p_S " +
                 (r.candidates().empty() ? std::string("-")
                                         : std::to_string(r.candidates().front().p_success()).substr(0, 5) + " .. " +
                                               std::to_string(r.candidates().back().p_success()).substr(0, 5)) +
                 ")");
  Expected<msg::GraspOutcome> out = e.s.execute_grasp(r);
  e.rec.times.execution_s += since(t);
  if (!out) return out.failure();
  e.rec.times.arm_motion_sim_s += out->transit_time_s() + out->sim_time_s();
  e.rec.outcome = *out;
  e.pictures.add_executed(*out, e.map->map, e.views.back().frame);
  e.rec.report["grasps"] = {{"sampled", g->grasps().size()},
                            {"mean_entropy", g->mean_entropy()},
                            {"best_p_success", g->grasps().empty() ? 0.0 : g->grasps().front().p_success()},
                            {"sent_to_arm", r.candidates().size()},
                            {"too_narrow", too_narrow},
                            {"inference_compute_s", g->compute_s()},
                            {"grasp_model", g->grasp_model().to_string()},
                            {"picture", "grasps.png"}};
  const Eigen::Vector3d gp = msg_convert::to_eigen(out->executed().pose().position());
  e.rec.report["execution"] = {{"outcome", outcome_name(out->outcome())},
                               {"executed_index", out->executed_index()},
                               {"p_success", out->executed().p_success()},
                               {"width_m", out->executed().width_m()},
                               {"grasp_position_m", {gp.x(), gp.y(), gp.z()}},
                               {"final_width_m", out->final_width_m()},
                               {"target_contact", out->target_contact()},
                               {"lifted_object_id", out->lifted_object_id()},
                               {"target_lift_m", out->target_lift_m()},
                               {"transit_sim_s", out->transit_time_s()},
                               {"grasp_sim_s", out->sim_time_s()},
                               {"wall_s", out->wall_time_s()},
                               {"details", out->details().to_string()},
                               {"picture", "executed.png"}};
  char line[300];
  std::snprintf(line, sizeof(line), "grasp execution: %s (candidate %d, p_S %.3f, target lifted %.1f cm; %.1f s): %s",
                outcome_name(out->outcome()), out->executed_index(), out->executed().p_success(),
                100 * out->target_lift_m(), since(t), out->details().to_string().c_str());
  e.progress(msg::PHASE_GRASP_EXECUTION, e.n(), line);
  return {};
}

}  // namespace

std::vector<msg::Grasp> grasps_to_execute(const std::vector<msg::Grasp>& grasps, std::uint32_t top, double min_width_m,
                                          int* too_narrow) {
  std::vector<msg::Grasp> out;
  *too_narrow = 0;
  for (const msg::Grasp& g : grasps) {
    if (out.size() >= top) break;
    if (g.width_m() < min_width_m) {
      ++*too_narrow;
      continue;
    }
    out.push_back(g);
  }
  return out;
}

const char* outcome_name(msg::GraspOutcomeKind kind) {
  switch (kind) {
    case msg::GRASP_SUCCESS: return "success";
    case msg::GRASP_DROP: return "drop";
    case msg::GRASP_FAIL: return "fail";
    case msg::GRASP_INVALID: return "invalid";
  }
  return "unknown";
}

json ModuleTimes::to_json() const {
  return {{"scene_reset_s", round_to(scene_reset_s, 1e-3)},   {"camera_moves_s", round_to(camera_moves_s, 1e-3)},
          {"arm_motion_sim_s", round_to(arm_motion_sim_s, 1e-3)}, {"mapping_s", round_to(mapping_s, 1e-3)},
          {"inference_s", round_to(inference_s, 1e-3)},       {"view_selection_s", round_to(view_selection_s, 1e-3)},
          {"execution_s", round_to(execution_s, 1e-3)},       {"total_s", round_to(total_s, 1e-3)}};
}

EpisodeRecord run_episode(EpisodeServices& services, const EpisodeOptions& o) {
  EpisodeRecord rec;
  rec.options = o;
  rec.report = {{"episode_id", o.episode_id},
                {"method", o.method},
                {"scene", {{"kind", o.scene_kind}, {"seed", o.seed}, {"num_objects", o.num_objects}}},
                {"settings", {{"fixed_views", o.fixed_views}, {"active_views", o.method == "fixed" ? 0 : o.active_views},
                              {"candidates", o.candidates}, {"lambda", o.lambda},
                              {"ig_grasps", o.ig_grasps}, {"ig_steps", o.ig_steps}, {"ig_fit_steps", o.ig_fit_steps},
                              {"exec_grasps", o.exec_grasps}, {"exec_steps", o.exec_steps},
                              {"exec_fit_steps", o.exec_fit_steps}, {"execute_top", o.execute_top},
                              {"min_grasp_width_m", o.min_grasp_width_m}}},
                {"views", json::array()},
                {"maps", json::array()},
                {"active_steps", json::array()}};
  Progress progress(services.node(), o);
  Episode e{o, services, progress, rec, EpisodePictures(o.out_dir), Eigen::Vector3d(0.5, 0, 0), {}, std::nullopt};

  // Safe points between calls: a signal that arrives while no call waits ends the episode here.
  auto stop_point = [&](const char* phase) -> Expected<void> {
    if (dds::shutdown_requested()) return e.fail(phase, service_clients::interrupted_failure("orchestrator"));
    return {};
  };
  auto phases = [&]() -> Expected<void> {
    if (auto r = reset_scene(e); !r) return r;
    const auto fixed = views::episode_fixed_views(e.target, o.fixed_views, o.view_radius_m, o.view_polar_deg * M_PI / 180);
    for (std::size_t v = 0; v < fixed.size(); ++v) {
      if (auto r = stop_point("fixed"); !r) return r;
      Expected<void> got = capture_view(e, fixed[v], {{"kind", "fixed"}, {"index", v}});
      if (!got && got.failure().status != msg::STATUS_UNREACHABLE) return e.fail("fixed", got.failure());
      if (!got) progress(msg::PHASE_CAPTURE, e.n(), "fixed view " + std::to_string(v) + " skipped: " + got.failure().reason);
    }
    if (e.views.empty()) return e.fail("fixed", Failure::unreachable("none of the fixed views could be reached"));
    if (auto r = stop_point("fixed"); !r) return r;
    if (auto r = map_views(e); !r) return e.fail("fixed", r.failure());
    const int active = o.method == "fixed" ? 0 : o.active_views;
    for (int step = 0; step < active; ++step) {
      if (auto r = stop_point("active"); !r) return r;
      if (auto r = active_step(e, step); !r) return e.fail("active", r.failure());
    }
    if (auto r = stop_point("execute"); !r) return r;
    if (auto r = execute(e); !r) return e.fail("execute", r.failure());
    return {};
  };
  const Expected<void> done = phases();
  rec.completed = done.ok();
  rec.view_ids = e.view_ids();
  rec.times.total_s = progress.elapsed();
  rec.report["completed"] = rec.completed;
  if (!rec.completed) rec.report["failure"] = {{"phase", rec.failed_phase}, {"reason", rec.failure}};
  rec.report["interrupted"] = rec.interrupted;
  rec.report["times"] = rec.times.to_json();
  e.pictures.finish();
  if (rec.completed)
    progress(msg::PHASE_DONE, e.n(),
             std::string("done: ") + outcome_name(rec.outcome->outcome()) + " after " + std::to_string(e.n()) + " views");
  return rec;
}

msg::EpisodeResult to_result_msg(const EpisodeRecord& r) {
  msg::EpisodeResult m;
  m.reply().stamp(dds::now_stamp());
  m.reply().status(r.completed ? msg::STATUS_OK : msg::STATUS_INTERNAL);
  m.reply().reason(dds::fit_reason(r.failure));
  m.episode_id(r.options.episode_id);
  m.completed(r.completed);
  m.view_method(view_method(r.options.method));
  m.seed(r.options.seed);
  if (r.outcome) {
    m.outcome(r.outcome->outcome());
    m.p_success_executed(r.outcome->executed().p_success());
  } else {
    m.outcome(msg::GRASP_INVALID);
  }
  m.views_captured(static_cast<std::uint32_t>(r.view_ids.size()));
  m.view_ids(r.view_ids);
  m.mean_entropy_final(r.mean_entropy_final);
  m.grasp_model(r.grasp_model.substr(0, 64));
  m.total_time_s(r.times.total_s);
  m.view_selection_time_s(r.times.view_selection_s);
  m.mapping_time_s(r.times.mapping_s);
  m.inference_time_s(r.times.inference_s);
  m.execution_time_s(r.times.execution_s);
  m.arm_motion_sim_s(r.times.arm_motion_sim_s);
  m.details(dds::fit_reason(r.completed ? std::string(outcome_name(r.outcome->outcome())) + ": " +
                                              r.outcome->details().to_string()
                                        : r.failed_phase + ": " + r.failure));
  return m;
}

}  // namespace agdds::orchestrator
