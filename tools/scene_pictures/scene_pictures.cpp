// scene_pictures: PNGs of a seeded arm_sim scene. Two views: "wrist" (the robot's wrist camera,
// moved by IK to look at the target from the robot's side) and "overview" (an external camera
// that sees the robot looking at the clutter). For each: <view>_rgb.png, <view>_depth.png
// (colour map, black = no return) and <view>_target_mask.png.

#include "agdds/cli/cli.hpp"
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/arm_sim/scene_rendering.hpp"
#include "agdds/image_io/image_io.hpp"
#include "agdds/robot/inverse_kinematics.hpp"

using namespace agdds;

namespace {

// Depth goes through image_io::colorize_depth, the one depth colour map of the project (near =
// warm, black = no return), with its legend, so these PNGs read like the episode and export ones.
void write_frame(const arm_sim::RgbdFrame& f, const std::string& prefix) {
  image_io::write_png(prefix + "_rgb.png", {f.width, f.height, f.rgb});
  const auto [lo, hi] = image_io::depth_display_range(f.width, f.height, f.depth_m.data());
  image_io::write_png(prefix + "_depth.png",
                      image_io::with_depth_legend(image_io::colorize_depth(f.width, f.height, f.depth_m.data(), lo, hi), lo, hi));
  image_io::RgbImage mask{f.width, f.height, std::vector<std::uint8_t>(f.target_mask.size() * 3)};
  for (std::size_t i = 0; i < f.target_mask.size(); ++i)
    mask.rgb[3 * i] = mask.rgb[3 * i + 1] = mask.rgb[3 * i + 2] = f.target_mask[i];
  image_io::write_png(prefix + "_target_mask.png", mask);
  std::printf("%s: valid depth %.3f, depth range %.3f..%.3f m (colour map 2nd..98th percentile)\n", prefix.c_str(),
              f.valid_depth_ratio(), lo, hi);
}

}  // namespace

int run(int argc, char** argv) {
  agdds::cli::App app{"PNG pictures of an arm_sim scene"};
  std::uint64_t seed = 1;
  std::string kind = "pile", out = ".";
  int width = 320, height = 240;
  double radius_m = 0.4, polar_deg = 45.0, azimuth_deg = 180.0, noise = 0.0;
  app.add_option("--seed", seed);
  app.add_option("--kind", kind)->check(agdds::cli::IsMember({"pile", "packed"}));
  app.add_option("--out", out, "output folder (created if missing)");
  app.add_option("--width", width)->check(agdds::cli::PositiveNumber);
  app.add_option("--height", height)->check(agdds::cli::PositiveNumber);
  app.add_option("--radius", radius_m, "wrist camera distance from the target, m");
  app.add_option("--polar", polar_deg, "wrist view angle from vertical, deg");
  app.add_option("--azimuth", azimuth_deg, "wrist view azimuth about the target, deg (180 = from the robot's side)");
  app.add_option("--noise", noise, "depth noise std at 1 m, m");
  AGDDS_CLI_PARSE(app, argc, argv);
  // Before the settling (seconds): a folder that cannot be made fails now, not after the work.
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out)) {
    std::fprintf(stderr, "scene_pictures: cannot create the output folder %s: %s\n", out.c_str(),
                 ec ? ec.message().c_str() : "a file of that name exists");
    return 1;
  }

  arm_sim::SettleReport rep;
  arm_sim::SceneOptions so;
  so.cache_dir = arm_sim::default_scene_cache_dir();
  const arm_sim::Scene scene = kind == "pile" ? arm_sim::generate_pile_scene(seed, so, &rep)
                                              : arm_sim::generate_packed_scene(seed, so, &rep);
  if (!rep.cache_problem.empty()) std::fprintf(stderr, "settled-scene cache: %s\n", rep.cache_problem.c_str());
  std::printf("%s scene seed %llu: %zu objects, target %d, settling %.2f s CPU%s\n", kind.c_str(), (unsigned long long)seed,
              scene.objects.size(), scene.target_id, rep.cpu_s, rep.from_cache ? " (settled-scene cache)" : "");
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

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // e.g. a PNG that cannot be written
    std::fprintf(stderr, "scene_pictures: %s\n", e.what());
    return 1;
  }
}
