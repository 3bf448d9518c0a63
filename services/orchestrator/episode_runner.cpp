#include "episode_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "agdds/dds/request_reply.hpp"
#include "agdds/dds/status_publisher.hpp"
#include "agdds/image_io/image_io.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/frame_convert.hpp"
#include "agdds/msg_convert/map_convert.hpp"
#include "agdds/msg_convert/map_versions.hpp"
#include "agdds/frames/map_pictures.hpp"
#include "agdds/splat/splat_renderer.hpp"
#include "agdds/views/candidate_views.hpp"

namespace agdds::orchestrator {
namespace {

using dds::Millis;
using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

class Progress {
 public:
  Progress(dds::Node& node, const EpisodeOptions& o) : writer_(node, dds::topics::episode_progress()), o_(o) {}
  void report(msg::EpisodePhase phase, uint32_t views, uint32_t planned, const std::string& text) {
    std::printf("[episode %s] %6.1f s  %s\n", o_.episode_id.c_str(), since(t0_), text.c_str());
    std::fflush(stdout);
    msg::EpisodeProgress p;
    p.header().stamp(dds::now_stamp());
    p.episode_id(o_.episode_id);
    p.phase(phase);
    p.views_captured(views);
    p.views_planned(planned);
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

// Services seen on the status topic within `wait`, by name.
std::map<std::string, msg::ServiceStatus> running_services(dds::Reader<msg::ServiceStatus>& status, Millis wait) {
  std::map<std::string, msg::ServiceStatus> out;
  const auto deadline = Clock::now() + wait;
  while (Clock::now() < deadline)
    if (auto s = status.take(Millis(100)))
      if (s->state() != msg::SERVICE_STOPPING) out[s->service_name().to_string()] = *s;
  return out;
}

msg::SceneKind scene_kind(const std::string& k) {
  if (k == "pile") return msg::SCENE_PILE;
  if (k == "packed") return msg::SCENE_PACKED;
  if (k == "single") return msg::SCENE_SINGLE;
  throw std::invalid_argument("unknown scene kind '" + k + "' (pile, packed, single)");
}


// Waits for the mapping service's map of the captured views, relaying its progress; records the
// map in the report and draws map.png (the map rendered at each captured camera next to the image).
bool map_fixed_views(const EpisodeOptions& o, const std::vector<msg::RgbdFrame>& frames,
                     const msg_convert::MapVersionStore& map_versions,
                     dds::Reader<msg::MappingProgress>& mapping_progress, dds::Reader<msg::FrameStatus>& frame_status,
                     Progress& progress, json& report) {
  namespace fs = std::filesystem;
  const auto t = Clock::now();
  std::vector<uint32_t> ids;
  for (const auto& f : frames) ids.push_back(f.view_id());
  const uint32_t n = static_cast<uint32_t>(frames.size());
  auto covers_views = [&](const msg::GaussianMap& m) {
    if (m.episode_id().to_string() != o.episode_id) return false;
    for (uint32_t id : ids)
      if (std::find(m.view_ids().begin(), m.view_ids().end(), id) == m.view_ids().end()) return false;
    return true;
  };
  progress.report(msg::PHASE_MAPPING, n, o.fixed_views, "mapping: waiting for the map of views " + json(ids).dump());
  std::optional<msg_convert::MapVersion> found;
  const auto deadline = Clock::now() + std::chrono::duration<double>(o.mapping_timeout_s);
  uint32_t last_step_reported = 0;
  while (!found && Clock::now() < deadline) {
    found = map_versions.wait_latest(o.episode_id, covers_views, Millis(200));
    for (const auto& st : frame_status.take_all()) {
      if (st.episode_id().to_string() == o.episode_id && !st.accepted()) {
        progress.report(msg::PHASE_MAPPING, n, o.fixed_views,
                        "mapping rejected view " + std::to_string(st.view_id()) + ": " + st.reason().to_string());
        report["stages"].push_back({{"stage", "mapping"}, {"ok", false}, {"detail", st.reason().to_string()}, {"time_s", since(t)}});
        return false;
      }
    }
    for (const auto& p : mapping_progress.take_all()) {
      if (p.episode_id().to_string() != o.episode_id) continue;
      if (p.step() == p.total_steps() || p.step() >= last_step_reported + 250) {
        last_step_reported = p.step() == p.total_steps() ? 0 : p.step();
        char line[160];
        std::snprintf(line, sizeof(line), "mapping: map v%llu step %u/%u, loss %.4f, %u Gaussians",
                      static_cast<unsigned long long>(p.map_version()), p.step(), p.total_steps(), p.loss(),
                      p.num_gaussians());
        progress.report(msg::PHASE_MAPPING, n, o.fixed_views, line);
      }
    }
  }
  if (!found) {
    const std::string why = "no map of the captured views within " + std::to_string(int(o.mapping_timeout_s)) + " s";
    progress.report(msg::PHASE_ABORTED, n, o.fixed_views, "mapping: " + why);
    report["stages"].push_back({{"stage", "mapping"}, {"ok", false}, {"detail", why}, {"time_s", since(t)}});
    return false;
  }
  const msg::GaussianMap* map = &found->map;
  const uint64_t version = map->map_version();
  // The mapping service publishes H_D before the map, so it is normally there already.
  const auto h = found->fisher ? found->fisher : map_versions.wait_fisher(o.episode_id, version, Millis(5000));
  double h_sum = 0;
  if (h)
    for (float v : h->h_means()) h_sum += v;

  // The map at each captured camera, at the camera's resolution.
  json psnr = json::array();
  std::vector<image_io::RgbImage> rows;
  try {
    const splat::GaussianMap gm = msg_convert::to_splat_map(*map);
    splat::SplatRenderer renderer(splat::RenderSettings{1});
    splat::RenderImages img;
    msg_convert::FrameConversionSettings full;
    full.downsample = 1;
    for (const auto& f : frames) {
      const Expected<frames::TrainingFrame> tf = msg_convert::to_training_frame(f, full);
      if (!tf) continue;
      const frames::TrainingFrame& frame = *tf;
      renderer.render(gm, frame.camera, frame.world_T_camera, img);
      psnr.push_back(std::round(100 * frames::rgb_psnr(img.rgb, frame.rgb)) / 100);
      rows.push_back(frames::camera_vs_map_row(frame, img, "view " + std::to_string(f.view_id())));
    }
    if (!rows.empty()) image_io::write_png((fs::path(o.out_dir) / "map.png").string(), image_io::vstack(rows));
  } catch (const std::exception& e) {
    progress.report(msg::PHASE_MAPPING, n, o.fixed_views, std::string("map picture failed: ") + e.what());
  }
  report["map"] = {{"version", version},
                   {"view_ids", map->view_ids()},
                   {"num_gaussians", map->num_gaussians()},
                   {"training_steps", map->training_steps()},
                   {"final_loss", map->final_loss()},
                   {"h_d_received", h.has_value()},
                   {"h_d_sum", h_sum},
                   {"psnr_at_views_db", psnr},
                   {"time_s", since(t)}};
  report["stages"].push_back({{"stage", "mapping"}, {"ok", true},
                              {"detail", "map v" + std::to_string(version) + ", " + std::to_string(map->num_gaussians()) + " Gaussians"},
                              {"time_s", since(t)}});
  char line[200];
  std::snprintf(line, sizeof(line), "mapping: map v%llu of %u views: %u Gaussians, %u steps, PSNR at the views %s dB (%.1f s)",
                static_cast<unsigned long long>(version), n, map->num_gaussians(), map->training_steps(),
                psnr.dump().c_str(), since(t));
  progress.report(msg::PHASE_MAPPING, n, o.fixed_views, line);
  return true;
}

}  // namespace

int run_episode(dds::Node& node, const EpisodeOptions& o) {
  namespace fs = std::filesystem;
  fs::create_directories(fs::path(o.out_dir) / "views");
  Progress progress(node, o);
  dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status(), nullptr, 4096);
  dds::Client<msg::SceneResetRequest, msg::SceneDescription> scene_client(node, dds::topics::scene_reset_request(),
                                                                          dds::topics::scene_reset_reply());
  dds::Client<msg::CameraMoveRequest, msg::CameraMoveReply> camera_client(node, dds::topics::camera_move_request(),
                                                                          dds::topics::camera_move_reply());
  dds::Reader<msg::RgbdFrame> frames(node, dds::topics::rgbd_frames(), nullptr, 8);
  json report{{"episode_id", o.episode_id},
              {"scene", {{"kind", o.scene_kind}, {"seed", o.seed}, {"num_objects", o.num_objects}}},
              {"stages", json::array()}};
  auto stage = [&](const std::string& name, bool ok, const std::string& detail, double secs) {
    report["stages"].push_back({{"stage", name}, {"ok", ok}, {"detail", detail}, {"time_s", secs}});
  };
  const Millis timeout(static_cast<int>(o.service_timeout_s * 1000));
  int rc = 0;
  std::vector<msg::RgbdFrame> captured_frames;
  // Created before the scene exists, so nothing the services publish for this episode is missed.
  msg_convert::MapVersionStore map_versions;  // maps and their H_D joined by (episode, version)
  dds::Reader<msg::GaussianMap> maps(node, dds::topics::gaussian_map(),
                                     [&](const msg::GaussianMap& m) { map_versions.add(m); });
  dds::Reader<msg::FisherDiagonal> fisher(node, dds::topics::fisher_diagonal(),
                                          [&](const msg::FisherDiagonal& f) { map_versions.add(f); });
  dds::Reader<msg::MappingProgress> mapping_progress(node, dds::topics::mapping_progress(), nullptr, 4096);
  dds::Reader<msg::FrameStatus> frame_status(node, dds::topics::frame_status(), nullptr, 1024);

  progress.report(msg::PHASE_IDLE, 0, o.fixed_views, "waiting for arm_sim");
  if (!scene_client.wait_for_server(timeout) || !camera_client.wait_for_server(timeout) ||
      !frames.wait_for_writers(1, timeout)) {
    progress.report(msg::PHASE_ABORTED, 0, o.fixed_views, "arm_sim did not answer: is arm_sim_service running?");
    return 1;
  }

  // 1. Scene.
  auto t = Clock::now();
  msg::SceneResetRequest reset;
  reset.episode_id(o.episode_id);
  reset.kind(scene_kind(o.scene_kind));
  reset.seed(o.seed);
  reset.num_objects(o.num_objects);
  reset.target_object_id(-1);
  progress.report(msg::PHASE_SCENE_RESET, 0, o.fixed_views,
                  "scene reset: " + o.scene_kind + ", seed " + std::to_string(o.seed) + ", " +
                      std::to_string(o.num_objects) + " objects (settling in Simbody)");
  auto scene = scene_client.call(reset, Millis(300000));
  if (!scene.ok()) {
    const std::string why = scene ? scene.reply->reply().reason().to_string() : scene.error;
    progress.report(msg::PHASE_ABORTED, 0, o.fixed_views, "scene reset failed: " + why);
    stage("scene_reset", false, why, since(t));
    rc = 1;
  } else {
    const auto& d = *scene.reply;
    Eigen::Vector3d target(0.5, 0, 0);
    std::string target_family;
    json objects = json::array();
    for (const auto& ob : d.objects()) {
      const Eigen::Vector3d p = msg_convert::to_eigen(ob.pose().position());
      objects.push_back({{"id", ob.object_id()}, {"family", ob.shape_family().to_string()},
                         {"position_m", {p.x(), p.y(), p.z()}}, {"mass_kg", ob.mass_kg()}});
      if (ob.object_id() == d.target_object_id()) {
        target = p + Eigen::Vector3d(0, 0, 0.5 * ob.extent_m().z());
        target_family = ob.shape_family().to_string();
      }
    }
    report["scene"]["objects"] = objects;
    report["scene"]["target_object_id"] = d.target_object_id();
    char hash[32];
    std::snprintf(hash, sizeof(hash), "%016llx", static_cast<unsigned long long>(d.scene_hash()));
    report["scene"]["hash"] = hash;
    stage("scene_reset", true, std::to_string(d.objects().size()) + " objects", since(t));
    progress.report(msg::PHASE_SCENE_RESET, 0, o.fixed_views,
                    "scene ready: " + std::to_string(d.objects().size()) + " objects, target " +
                        std::to_string(d.target_object_id()) + " (" + target_family + "), hash " + hash);

    // 2. Fixed views, evenly spread over the reachable side of the target.
    const auto views = views::episode_fixed_views(target, o.fixed_views, o.view_radius_m, o.view_polar_deg * M_PI / 180);
    std::vector<image_io::RgbImage> sheet_rows;
    json views_json = json::array();
    captured_frames.clear();
    uint32_t captured = 0;
    for (size_t v = 0; v < views.size(); ++v) {
      t = Clock::now();
      msg::CameraMoveRequest move;
      move.episode_id(o.episode_id);
      move.view_id(static_cast<uint32_t>(v));
      move.target_camera_pose(msg_convert::to_msg(views[v]));
      move.capture(true);
      progress.report(msg::PHASE_CAPTURE, captured, o.fixed_views,
                      "view " + std::to_string(v + 1) + "/" + std::to_string(views.size()) + ": moving the camera");
      auto r = camera_client.call(move, Millis(60000));
      if (!r.ok()) {
        const std::string why = r ? r.reply->reply().reason().to_string() : r.error;
        progress.report(msg::PHASE_CAPTURE, captured, o.fixed_views, "view " + std::to_string(v + 1) + " skipped: " + why);
        views_json.push_back({{"view_id", v}, {"reached", false}, {"reason", why}});
        continue;
      }
      auto f = frames.wait_for([&](const msg::RgbdFrame& fr) { return fr.view_id() == v && fr.episode_id() == o.episode_id; },
                               Millis(10000));
      if (!f) {
        views_json.push_back({{"view_id", v}, {"reached", true}, {"reason", "frame did not arrive"}});
        rc = 1;
        continue;
      }
      ++captured;
      captured_frames.push_back(*f);
      const int w = static_cast<int>(f->intrinsics().width()), h = static_cast<int>(f->intrinsics().height());
      size_t valid = 0, target_px = 0;
      for (size_t i = 0; i < f->depth_m().size(); ++i) {
        valid += f->depth_m()[i] > 0;
        target_px += f->target_mask()[i] != 0;
      }
      image_io::RgbImage rgb{w, h, std::vector<uint8_t>(f->rgb().begin(), f->rgb().end())};
      const auto depth = image_io::colorize_depth(w, h, f->depth_m().data());
      const auto overlay = image_io::overlay_mask(w, h, f->rgb().data(), f->target_mask().data());
      char name[64];
      std::snprintf(name, sizeof(name), "view_%02zu", v);
      const std::string base = (fs::path(o.out_dir) / "views" / name).string();
      image_io::write_png(base + "_rgb.png", rgb);
      image_io::write_png(base + "_depth.png", depth);
      image_io::write_png(base + "_target.png", overlay);
      sheet_rows.push_back(image_io::hstack({rgb, depth, overlay}, {std::string(name) + " rgb", "depth", "target"}));
      const Eigen::Vector3d p = msg_convert::to_eigen(r.reply->achieved_camera_pose().position());
      views_json.push_back({{"view_id", v},
                            {"reached", true},
                            {"camera_position_m", {p.x(), p.y(), p.z()}},
                            {"position_error_m", r.reply->position_error_m()},
                            {"arm_motion_s", r.reply->motion_time_s()},
                            {"valid_depth_ratio", double(valid) / (w * h)},
                            {"target_pixels", target_px},
                            {"time_s", since(t)}});
      char line[200];
      std::snprintf(line, sizeof(line),
                    "view %zu/%zu captured: %dx%d, %.0f%% valid depth, %zu target pixels (arm moved %.1f s simulated; %.1f s)",
                    v + 1, views.size(), w, h, 100.0 * valid / (w * h), target_px, r.reply->motion_time_s(), since(t));
      progress.report(msg::PHASE_CAPTURE, captured, o.fixed_views, line);
    }
    report["views"] = views_json;
    stage("fixed_views", captured == views.size(), std::to_string(captured) + "/" + std::to_string(views.size()) + " captured", 0);
    if (captured != views.size()) rc = 1;
    if (!sheet_rows.empty()) image_io::write_png((fs::path(o.out_dir) / "views.png").string(), image_io::vstack(sheet_rows));
  }

  // 3. Later stages run when their services are up; say plainly which are not.
  const auto services = running_services(status, Millis(1500));
  report["services_running"] = json::array();
  for (const auto& [name, st] : services) report["services_running"].push_back(name);
  if (rc == 0 && services.count("mapping") && !captured_frames.empty()) {
    if (!map_fixed_views(o, captured_frames, map_versions, mapping_progress, frame_status, progress, report)) rc = 1;
  }
  json missing = json::array();
  for (const char* s : {"mapping", "inference", "view_selection"})
    if (!services.count(s)) missing.push_back(s);
  if (!missing.empty()) {
    std::string list;
    for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m.get<std::string>();
    const bool mapped = report.contains("map");
    report["stopped_after"] = mapped ? "mapping" : "fixed_views";
    report["not_run"] = std::string(mapped ? "" : "mapping, ") +
                        "grasp sampling, active view selection and grasp execution: services not running (" + list + ")";
    progress.report(msg::PHASE_DONE, captured_frames.size(), o.fixed_views,
                    std::string("stopping after the ") + (mapped ? "map of the fixed views" : "fixed views") + ": no " +
                        list + " service is running in this launch");
  }
  report["total_time_s"] = progress.elapsed();

  std::ofstream(fs::path(o.out_dir) / "report.json") << report.dump(2) << "\n";
  std::ofstream md(fs::path(o.out_dir) / "report.md");
  md << "# Episode " << o.episode_id << "\n\n"
     << "Scene: " << o.scene_kind << ", seed " << o.seed << ", " << report["scene"].value("objects", json::array()).size()
     << " objects, target " << report["scene"].value("target_object_id", -1) << ", hash "
     << report["scene"].value("hash", std::string("-")) << "\n\n| view | reached | valid depth | target px | camera error (mm) | arm move (s, simulated) |\n|---:|---|---:|---:|---:|---:|\n";
  for (const auto& v : report.value("views", json::array()))
    md << "| " << v["view_id"] << " | " << (v["reached"].get<bool>() ? "yes" : "no") << " | "
       << (v.contains("valid_depth_ratio") ? std::to_string(int(100 * v["valid_depth_ratio"].get<double>())) + " %" : "-")
       << " | " << v.value("target_pixels", 0) << " | "
       << (v.contains("position_error_m") ? std::to_string(1000 * v["position_error_m"].get<double>()) : "-") << " | "
       << (v.contains("arm_motion_s") ? std::to_string(v["arm_motion_s"].get<double>()) : "-") << " |\n";
  if (report.contains("map")) {
    const json& m = report["map"];
    char line[256];
    std::snprintf(line, sizeof(line), ": %d Gaussians, %d training steps, final loss %.4f, H_D sum %.4g; ",
                  m["num_gaussians"].get<int>(), m["training_steps"].get<int>(), m["final_loss"].get<double>(),
                  m["h_d_sum"].get<double>());
    char took[64];
    std::snprintf(took, sizeof(took), " dB (%.1f s)", m["time_s"].get<double>());
    md << "\nMap v" << m["version"] << " of views " << m["view_ids"].dump() << line
       << "PSNR of the map at the captured views " << m["psnr_at_views_db"].dump() << took << "\n\n![map](map.png)\n";
  }
  if (report.contains("not_run")) md << "\nNot run: " << report["not_run"].get<std::string>() << "\n";
  md << "\n![views](views.png)\n";
  std::printf("[episode %s] report: %s/report.md, pictures: %s/views.png\n", o.episode_id.c_str(), o.out_dir.c_str(),
              o.out_dir.c_str());
  return rc;
}

}  // namespace agdds::orchestrator
