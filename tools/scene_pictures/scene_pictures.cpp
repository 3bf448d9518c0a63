// scene_pictures: PNGs of a seeded arm_sim scene. Two views: "wrist" (the robot's wrist camera,
// moved by IK to look at the target from the robot's side) and "overview" (an external camera
// that sees the robot looking at the clutter). For each: <view>_rgb.png, <view>_depth.png
// (colour map, black = no return) and <view>_target_mask.png.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/arm_sim/scene_rendering.hpp"
#include "agdds/robot/inverse_kinematics.hpp"

using namespace agdds;

namespace {

void write_frame(const arm_sim::RgbdFrame& f, const std::string& prefix) {
  cv::Mat rgb(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::imwrite(prefix + "_rgb.png", bgr);
  cv::Mat depth(f.height, f.width, CV_32F, const_cast<float*>(f.depth_m.data()));
  double lo = 1e9, hi = 0;
  for (float d : f.depth_m)
    if (d > 0) lo = std::min(lo, double(d)), hi = std::max(hi, double(d));
  cv::Mat scaled;
  depth.convertTo(scaled, CV_8U, 255.0 / std::max(1e-6, hi - lo), -255.0 * lo / std::max(1e-6, hi - lo));
  cv::Mat coloured;
  cv::applyColorMap(scaled, coloured, cv::COLORMAP_TURBO);
  coloured.setTo(cv::Scalar(0, 0, 0), depth <= 0);
  cv::imwrite(prefix + "_depth.png", coloured);
  cv::imwrite(prefix + "_target_mask.png", cv::Mat(f.height, f.width, CV_8U, const_cast<std::uint8_t*>(f.target_mask.data())));
  std::printf("%s: valid depth %.3f, depth range %.3f..%.3f m\n", prefix.c_str(), f.valid_depth_ratio(), lo, hi);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"PNG pictures of an arm_sim scene"};
  std::uint64_t seed = 1;
  std::string kind = "pile", out = ".";
  int width = 320, height = 240;
  double radius_m = 0.4, polar_deg = 45.0, azimuth_deg = 180.0, noise = 0.0;
  app.add_option("--seed", seed);
  app.add_option("--kind", kind)->check(CLI::IsMember({"pile", "packed"}));
  app.add_option("--out", out, "output folder (must exist)");
  app.add_option("--width", width)->check(CLI::PositiveNumber);
  app.add_option("--height", height)->check(CLI::PositiveNumber);
  app.add_option("--radius", radius_m, "wrist camera distance from the target, m");
  app.add_option("--polar", polar_deg, "wrist view angle from vertical, deg");
  app.add_option("--azimuth", azimuth_deg, "wrist view azimuth about the target, deg (180 = from the robot's side)");
  app.add_option("--noise", noise, "depth noise std at 1 m, m");
  CLI11_PARSE(app, argc, argv);

  arm_sim::SettleReport rep;
  const arm_sim::Scene scene = kind == "pile" ? arm_sim::generate_pile_scene(seed, {}, &rep)
                                              : arm_sim::generate_packed_scene(seed, {}, &rep);
  std::printf("%s scene seed %llu: %zu objects, target %d, settling %.2f s CPU\n", kind.c_str(), (unsigned long long)seed,
              scene.objects.size(), scene.target_id, rep.cpu_s);
  const auto model = robot::RobotModel::from_urdf_file(std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf");
  const arm_sim::RobotAppearance looks(model);
  const auto cam = camera::PinholeCamera::from_horizontal_fov(width, height, M_PI / 2);

  const arm_sim::SceneObject& target = scene.object(scene.target_id);
  const Eigen::Vector3d centre = target.world_T_object * target.model.bounds_centre_m;
  const double th = polar_deg * M_PI / 180, ph = azimuth_deg * M_PI / 180;
  const Eigen::Vector3d eye = centre + radius_m * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  const geometry::Pose wrist_view = geometry::look_at(eye, centre);
  const robot::IkResult ik = robot::solve_ik(model, "camera_link", wrist_view);
  arm_sim::SceneRenderOptions opt;
  opt.robot = &looks;
  opt.robot_q = ik.q;
  opt.noise = {noise, static_cast<std::uint32_t>(seed)};
  geometry::Pose camera_pose = wrist_view;
  if (ik.reachable) {
    camera_pose = model.link_pose(ik.q, "camera_link");
  } else {
    std::printf("wrist view unreachable (%s); rendering it without the robot\n", ik.reason.c_str());
    opt.robot = nullptr;
  }
  write_frame(arm_sim::render_scene(scene, cam, camera_pose, opt), out + "/wrist");

  // External camera behind and beside the robot, seeing arm, table and clutter.
  opt.robot = ik.reachable ? &looks : nullptr;
  opt.noise = {};
  const auto wide = camera::PinholeCamera::from_horizontal_fov(2 * width, 2 * height, 70.0 * M_PI / 180);
  write_frame(arm_sim::render_scene(scene, wide, geometry::look_at({-0.35, -0.95, 0.85}, {0.35, 0.0, 0.2}), opt), out + "/overview");
  return 0;
}
