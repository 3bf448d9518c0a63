// agdds_map_bench: how well the mapping service's training reproduces arm_sim pile scenes.
// For each seed: a pile scene, views on a sphere around the target (the orchestrator's two fixed
// views, then two more), each rendered by arm_sim and converted exactly as the mapping service
// converts RgbdFrames; a MappingSession trains after the 2nd, 3rd and 4th view (steps_per_view
// each); after 2 and after 4 views the map is compared with a held-out view never trained on, at
// the camera's resolution (the table; results.json also has the training resolution): PSNR of rgb
// (all pixels but ignored ones), depth mean absolute error on pixels with an observed return, IoU
// of rendered target probability > 0.5 against the target mask.

#include "agdds/cli/cli.hpp"
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/arm_sim/scene_rendering.hpp"
#include "agdds/image_io/image_io.hpp"
#include "agdds/frames/map_pictures.hpp"
#include "agdds/mapping/mapping_session.hpp"
#include "agdds/msg_convert/frame_convert.hpp"
#include "agdds/views/candidate_views.hpp"

namespace agdds {
namespace {

using Clock = std::chrono::steady_clock;

struct Quality {
  double psnr_db = 0, depth_mae_m = 0, target_iou = 0;
  int gaussians = 0;
  double train_s = 0;  ///< wall time of the training runs up to this point
  int steps = 0;
};

Quality evaluate(const splat::GaussianMap& map, const mapping::TrainingFrame& held_out, int threads,
                 splat::RenderImages& img) {
  splat::SplatRenderer renderer(splat::RenderSettings{threads});
  renderer.render(map, held_out.camera, held_out.world_T_camera, img);
  Quality q;
  double se = 0, depth_err = 0;
  long rgb_count = 0, depth_count = 0, inter = 0, uni = 0;
  for (std::size_t i = 0; i < held_out.depth_m.size(); ++i) {
    if (!held_out.ignore_mask.empty() && held_out.ignore_mask[i]) continue;
    for (std::size_t k = 0; k < 3; ++k) {
      const double d = std::min(1.0f, std::max(0.0f, img.rgb[3 * i + k])) - held_out.rgb[3 * i + k];
      se += d * d;
      ++rgb_count;
    }
    if (mapping::is_valid_depth(held_out.depth_m[i])) {
      depth_err += std::abs(img.depth_m[i] - held_out.depth_m[i]);
      ++depth_count;
    }
    const bool pred = img.target[i] > 0.5f, truth = held_out.target_mask[i] > 0.5f;
    inter += pred && truth;
    uni += pred || truth;
  }
  q.psnr_db = -10.0 * std::log10(std::max(1e-12, se / std::max(1L, rgb_count)));
  q.depth_mae_m = depth_count ? depth_err / depth_count : 0.0;
  q.target_iou = uni ? static_cast<double>(inter) / uni : 1.0;
  q.gaussians = map.size();
  return q;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  using namespace agdds;
  agdds::cli::App app{"Quality of the 3DGS map on arm_sim pile scenes: held-out PSNR, depth MAE, target IoU"};
  int seeds = 3, first_seed = 1, steps = 1000, downsample = 2, width = 320, height = 240, threads = 2;
  double voxel = 0.005;
  std::string out_dir = "out/map_bench";
  app.add_option("--seeds", seeds, "number of pile scenes")->check(agdds::cli::Range(1, 100));
  app.add_option("--first-seed", first_seed, "seed of the first scene");
  app.add_option("--steps-per-view", steps, "training steps after each new view")->check(agdds::cli::Range(0, 100000));
  app.add_option("--downsample", downsample, "train at 1/N of the camera resolution")->check(agdds::cli::Range(1, 8));
  app.add_option("--width", width, "camera width (px)")->check(agdds::cli::Range(16, 1024));
  app.add_option("--height", height, "camera height (px)")->check(agdds::cli::Range(16, 1024));
  app.add_option("--threads", threads, "renderer threads")->check(agdds::cli::Range(1, 64));
  app.add_option("--voxel-m", voxel, "initialisation voxel size (m)")->check(agdds::cli::Range(0.001, 0.1));
  app.add_option("--out-dir", out_dir, "where results.json and the PNGs go");
  AGDDS_CLI_PARSE(app, argc, argv);
  std::filesystem::create_directories(out_dir);

  const camera::PinholeCamera camera = camera::PinholeCamera::from_horizontal_fov(width, height, M_PI / 2);
  mapping::MappingSettings ms;
  ms.steps_per_view = steps;
  ms.trainer.thread_count = threads;
  ms.init.voxel_size_m = voxel;
  msg_convert::FrameConversionSettings conv;
  conv.downsample = downsample;

  nlohmann::json results = nlohmann::json::array();
  std::printf("| seed | views | Gaussians | held-out PSNR (dB) | depth MAE (mm) | target IoU | training (s) | steps/s |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  for (int s = first_seed; s < first_seed + seeds; ++s) {
    arm_sim::SceneOptions so;
    so.cache_dir = arm_sim::default_scene_cache_dir();
    const arm_sim::Scene scene = arm_sim::generate_pile_scene(static_cast<std::uint64_t>(s), so);
    const Eigen::Vector3d centre = scene.object(scene.target_id).world_T_object.translation();
    // The orchestrator's fixed views, two more from the other sides, and a held-out view between.
    std::vector<geometry::Pose> poses = views::fixed_views(centre, 0.40, 35 * M_PI / 180, {M_PI / 2, 3 * M_PI / 2});
    poses.push_back(views::sphere_view(centre, 0.45, 45 * M_PI / 180, M_PI));
    poses.push_back(views::sphere_view(centre, 0.35, 30 * M_PI / 180, 0.25 * M_PI));
    const geometry::Pose held_out_pose = views::sphere_view(centre, 0.42, 40 * M_PI / 180, 1.25 * M_PI);
    auto convert = [&](const geometry::Pose& pose, const msg_convert::FrameConversionSettings& how) {
      const msg::RgbdFrame m = msg_convert::to_frame_msg(arm_sim::render_scene(scene, camera, pose), camera, pose);
      return msg_convert::to_training_frame(m, how).value();  // throws with the reason
    };
    // The held-out view at the camera's own resolution (what a user compares with) and at the
    // training resolution.
    msg_convert::FrameConversionSettings full = conv;
    full.downsample = 1;
    const mapping::TrainingFrame held_out = convert(held_out_pose, full), held_out_train = convert(held_out_pose, conv);
    mapping::MappingSession session("bench", ms);
    double train_s = 0;
    splat::RenderImages img;
    for (std::size_t v = 0; v < poses.size(); ++v) {
      const std::string why = session.add_view(static_cast<std::uint32_t>(v), convert(poses[v], conv));
      if (!why.empty()) throw std::runtime_error("view refused: " + why);
      if (!session.ready_to_train()) continue;
      const auto t0 = Clock::now();
      const auto version = session.train([&](int step, int total, double loss, int n) {
        if (step % 250 == 0 || step == total)
          std::fprintf(stderr, "seed %d view %zu: step %d/%d loss %.4f gaussians %d\n", s, v + 1, step, total, loss, n);
      });
      train_s += std::chrono::duration<double>(Clock::now() - t0).count();
      const int views = static_cast<int>(v + 1);
      if (views != 2 && views != 4) continue;
      const Quality at_train = evaluate(version->map, held_out_train, threads, img);
      Quality q = evaluate(version->map, held_out, threads, img);
      q.train_s = train_s;
      q.steps = version->total_steps;
      std::printf("| %d | %d | %d | %.2f | %.2f | %.3f | %.1f | %.0f |\n", s, views, q.gaussians, q.psnr_db,
                  1000 * q.depth_mae_m, q.target_iou, q.train_s, q.steps / std::max(1e-9, q.train_s));
      std::fflush(stdout);
      results.push_back({{"seed", s}, {"views", views}, {"gaussians", q.gaussians}, {"psnr_db", q.psnr_db},
                         {"depth_mae_m", q.depth_mae_m}, {"target_iou", q.target_iou}, {"train_s", q.train_s},
                         {"steps", q.steps}, {"width", held_out.camera.width}, {"height", held_out.camera.height},
                         {"at_training_resolution",
                          {{"width", held_out_train.camera.width}, {"height", held_out_train.camera.height},
                           {"psnr_db", at_train.psnr_db}, {"depth_mae_m", at_train.depth_mae_m},
                           {"target_iou", at_train.target_iou}}}});
      const image_io::RgbImage row = frames::camera_vs_map_row(held_out, img, "held-out");
      image_io::write_png(out_dir + "/seed" + std::to_string(s) + "_views" + std::to_string(views) + ".png", row);
    }
  }
  std::ofstream(out_dir + "/results.json") << results.dump(2) << "\n";
  std::fprintf(stderr, "wrote %s/results.json and PNGs\n", out_dir.c_str());
  return 0;
}
