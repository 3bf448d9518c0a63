#include "episode_pictures.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "agdds/frames/map_pictures.hpp"
#include "agdds/grasp_eval/grasp_drawing.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/frame_convert.hpp"
#include "agdds/msg_convert/map_convert.hpp"
#include "agdds/splat/splat_renderer.hpp"

namespace agdds::orchestrator {
namespace {

namespace fs = std::filesystem;

image_io::RgbImage frame_rgb(const msg::RgbdFrame& f) {
  return {static_cast<int>(f.intrinsics().width()), static_cast<int>(f.intrinsics().height()),
          std::vector<std::uint8_t>(f.rgb().begin(), f.rgb().end())};
}

// The map rendered at a camera over light grey.
image_io::RgbImage render_map(const splat::GaussianMap& map, const camera::PinholeCamera& cam, const geometry::Pose& world_T_camera) {
  splat::SplatRenderer renderer(splat::RenderSettings{1});
  splat::RenderImages img;
  renderer.render(map, cam, world_T_camera, img);
  std::vector<float> rgb(img.rgb.size());
  for (int i = 0; i < img.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) rgb[3 * i + c] = img.rgb[3 * i + c] + (1.0f - img.alpha[i]) * 0.85f;
  return image_io::from_unit_floats(cam.width, cam.height, rgb.data(), 3);
}

std::vector<grasp_eval::GraspDrawing> drawings(const std::vector<msg::Grasp>& grasps) {
  std::vector<grasp_eval::GraspDrawing> out;
  for (const auto& g : grasps) out.push_back({msg_convert::to_pose(g.pose()), g.width_m(), g.p_success()});
  return out;
}

template <class F>
void guarded(const char* what, F&& draw) {
  try {
    draw();
  } catch (const std::exception& e) {
    spdlog::warn("orchestrator: picture {} not drawn: {}", what, e.what());
  }
}

}  // namespace

EpisodePictures::EpisodePictures(std::string out_dir) : out_dir_(std::move(out_dir)) {
  if (!out_dir_.empty()) fs::create_directories(fs::path(out_dir_) / "views");
}

std::string EpisodePictures::path(const std::string& name) const { return (fs::path(out_dir_) / name).string(); }

void EpisodePictures::add_view(const msg::RgbdFrame& f) {
  if (out_dir_.empty()) return;
  guarded("of a view", [&] {
    const int w = static_cast<int>(f.intrinsics().width()), h = static_cast<int>(f.intrinsics().height());
    const image_io::RgbImage rgb = frame_rgb(f);
    const auto depth = image_io::colorize_depth(w, h, f.depth_m().data());
    const auto overlay = image_io::overlay_mask(w, h, f.rgb().data(), f.target_mask().data());
    char name[64];
    std::snprintf(name, sizeof(name), "views/view_%02u", f.view_id());
    image_io::write_png(path(std::string(name) + "_rgb.png"), rgb);
    image_io::write_png(path(std::string(name) + "_depth.png"), depth);
    image_io::write_png(path(std::string(name) + "_target.png"), overlay);
    view_rows_.push_back(image_io::hstack({rgb, depth, overlay}, {"view " + std::to_string(f.view_id()) + " rgb", "depth", "target"}));
  });
}

nlohmann::json EpisodePictures::add_map(const msg::GaussianMap& map, const std::vector<CapturedView>& views) {
  nlohmann::json psnr = nlohmann::json::array();
  guarded("of the map", [&] {
    const splat::GaussianMap gm = msg_convert::to_splat_map(map);
    splat::SplatRenderer renderer(splat::RenderSettings{1});
    splat::RenderImages img;
    msg_convert::FrameConversionSettings full;
    full.downsample = 1;
    std::vector<image_io::RgbImage> rows;
    for (const auto& v : views) {
      const Expected<frames::TrainingFrame> tf = msg_convert::to_training_frame(v.frame, full);
      if (!tf) continue;
      renderer.render(gm, tf->camera, tf->world_T_camera, img);
      psnr.push_back(std::round(100 * frames::rgb_psnr(img.rgb, tf->rgb)) / 100);
      rows.push_back(frames::camera_vs_map_row(*tf, img, "map v" + std::to_string(map.map_version()) + " at view " +
                                                              std::to_string(v.frame.view_id())));
    }
    if (!out_dir_.empty() && !rows.empty())
      image_io::write_png(path("map_v" + std::to_string(map.map_version()) + ".png"), image_io::vstack(rows));
  });
  return psnr;
}

void EpisodePictures::add_candidates(int step, const msg::GaussianMap& map, const Eigen::Vector3d& target,
                                     const msg::ViewSelectReply& reply, const std::vector<CapturedView>& views_taken) {
  if (out_dir_.empty()) return;
  guarded("of the candidates", [&] {
    const camera::PinholeCamera cam = camera::PinholeCamera::from_horizontal_fov(480, 400, 80 * M_PI / 180);
    const geometry::Pose world_T_camera = geometry::look_at(target + Eigen::Vector3d(-0.25, 0, 1.1), target);
    const image_io::RgbImage bg = render_map(msg_convert::to_splat_map(map), cam, world_T_camera);
    cv::Mat m(bg.height, bg.width, CV_8UC3);
    std::copy(bg.rgb.begin(), bg.rgb.end(), m.data);
    const geometry::Pose camera_T_world = world_T_camera.inverse();
    auto pixel = [&](const msg::Pose& p, cv::Point* out) {
      const Eigen::Vector3d c = camera_T_world * msg_convert::to_eigen(p.position());
      if (c.z() < 0.05) return false;
      const Eigen::Vector2d uv = cam.project(c);
      *out = cv::Point(static_cast<int>(std::lround(uv.x())), static_cast<int>(std::lround(uv.y())));
      return true;
    };
    double best = 0, worst = 0;
    bool any = false;
    for (const auto& c : reply.candidates())
      if (c.reachable()) {
        best = any ? std::max(best, c.score()) : c.score();
        worst = any ? std::min(worst, c.score()) : c.score();
        any = true;
      }
    const double span = best > worst ? best - worst : 1.0;
    // Unreachable first, then reachable by increasing score, so the best lie on top.
    std::vector<std::size_t> order(reply.candidates().size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const auto &ca = reply.candidates()[a], &cb = reply.candidates()[b];
      if (ca.reachable() != cb.reachable()) return !ca.reachable();
      return ca.score() < cb.score();
    });
    for (std::size_t i : order) {
      const auto& c = reply.candidates()[i];
      cv::Point p;
      if (!pixel(c.camera_pose(), &p)) continue;
      if (!c.reachable()) {
        cv::circle(m, p, 3, cv::Scalar(150, 150, 150), cv::FILLED, cv::LINE_AA);
        continue;
      }
      const Eigen::Vector3i col = grasp_eval::p_success_colour((c.score() - worst) / span);
      cv::circle(m, p, 6, cv::Scalar(col.x(), col.y(), col.z()), cv::FILLED, cv::LINE_AA);
      cv::circle(m, p, 6, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    }
    for (const auto& v : views_taken) {
      cv::Point p;
      if (pixel(v.move.achieved_camera_pose(), &p))
        cv::rectangle(m, p - cv::Point(6, 6), p + cv::Point(6, 6), cv::Scalar(30, 60, 230), 2, cv::LINE_AA);
    }
    cv::Point t;
    msg::Pose tp;
    tp.position(msg_convert::to_msg(target));
    if (pixel(tp, &t)) cv::drawMarker(m, t, cv::Scalar(20, 20, 20), cv::MARKER_CROSS, 14, 2);
    if (reply.best().candidate_index() < reply.candidates().size()) {
      cv::Point p;
      if (pixel(reply.best().camera_pose(), &p)) {
        cv::circle(m, p, 11, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
        cv::circle(m, p, 13, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      }
    }
    int reachable = 0;
    for (const auto& c : reply.candidates()) reachable += c.reachable();
    char caption[200];
    std::snprintf(caption, sizeof(caption), "step %d: %d/%zu reachable, score %.2g (red)..%.2g (green)", step, reachable,
                  reply.candidates().size(), worst, best);
    cv::putText(m, caption, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(m, "ring: chosen  squares: views taken  grey: unreachable  +: target", cv::Point(8, bg.height - 10),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    image_io::RgbImage out{bg.width, bg.height, std::vector<std::uint8_t>(m.data, m.data + m.total() * 3)};
    image_io::write_png(path("candidates_step" + std::to_string(step) + ".png"), out);
  });
}

// Grasps are drawn at 480 px wide over the map rendered from the camera of `at_view` (the map is
// what the model saw; the camera image is often too small to read a gripper in).
void EpisodePictures::draw_grasps_at(const std::string& name, const msg::GaussianMap& map, const msg::RgbdFrame& at_view,
                                     const std::vector<msg::Grasp>& grasps, const std::string& caption) {
  const camera::PinholeCamera view_cam = msg_convert::to_camera(at_view.intrinsics());
  const camera::PinholeCamera cam =
      camera::PinholeCamera::from_horizontal_fov(480, 480 * view_cam.height / view_cam.width, view_cam.horizontal_fov());
  const geometry::Pose world_T_camera = msg_convert::to_pose(at_view.camera_pose());
  const image_io::RgbImage bg = render_map(msg_convert::to_splat_map(map), cam, world_T_camera);
  image_io::write_png(path(name), grasp_eval::draw_grasps(bg, cam, world_T_camera, drawings(grasps), caption));
}

void EpisodePictures::add_grasps(const msg::GraspSet& grasps, const msg::GaussianMap& map, const msg::RgbdFrame& f) {
  if (out_dir_.empty()) return;
  guarded("of the grasps", [&] {
    std::vector<msg::Grasp> top(grasps.grasps().begin(),
                                grasps.grasps().begin() + std::min<std::size_t>(64, grasps.grasps().size()));
    char caption[160];
    std::snprintf(caption, sizeof(caption), "best %zu of %zu grasps, map v%llu", top.size(), grasps.grasps().size(),
                  static_cast<unsigned long long>(grasps.map_version()));
    draw_grasps_at("grasps.png", map, f, top, caption);
  });
}

void EpisodePictures::add_executed(const msg::GraspOutcome& o, const msg::GaussianMap& map, const msg::RgbdFrame& f) {
  if (out_dir_.empty() || o.executed_index() < 0) return;
  guarded("of the executed grasp", [&] {
    static const char* names[] = {"success", "drop", "fail", "invalid"};
    char caption[200];
    std::snprintf(caption, sizeof(caption), "executed #%d: %s, lifted %.1f cm", o.executed_index(),
                  names[std::min<int>(o.outcome(), 3)], 100 * o.target_lift_m());
    draw_grasps_at("executed.png", map, f, {o.executed()}, caption);
  });
}

void EpisodePictures::finish() {
  if (out_dir_.empty() || view_rows_.empty()) return;
  guarded("views.png", [&] { image_io::write_png(path("views.png"), image_io::vstack(view_rows_)); });
}

}  // namespace agdds::orchestrator
