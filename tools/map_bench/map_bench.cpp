// agdds_map_bench: how well the mapping service's training reproduces arm_sim pile scenes.
// For each seed: a pile scene, views on a sphere around the target (the orchestrator's two fixed
// views, then two more), each rendered by arm_sim and converted exactly as the mapping service
// converts RgbdFrames; a MappingSession trains after the 2nd, 3rd and 4th view (steps_per_view
// each); after 2 and after 4 views the map is compared with a held-out view never trained on, at
// the camera's resolution (the table; results.json also has the training resolution): PSNR of rgb
// (all pixels but ignored ones), depth mean absolute error on pixels with an observed return, IoU
// of rendered target probability > 0.5 against the target mask. After 2, 3 and 4 views it also
// measures the target's fidelity against its true mesh (target_fidelity.hpp): target Gaussians to
// the surface and the seen surface to the target Gaussians, median and 90th percentile, and the
// target's pixels in each view; the last table is the summary over the seeds (docs/mapping.md).

#include "agdds/cli/cli.hpp"
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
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
#include "target_fidelity.hpp"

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

int target_pixels(const std::vector<std::uint8_t>& mask) {
  return static_cast<int>(std::count_if(mask.begin(), mask.end(), [](std::uint8_t m) { return m != 0; }));
}
int target_pixels(const std::vector<float>& mask) {
  return static_cast<int>(std::count_if(mask.begin(), mask.end(), [](float m) { return m > 0.5f; }));
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  using namespace agdds;
  agdds::cli::App app{"Quality of the 3DGS map on arm_sim pile scenes: held-out PSNR, depth MAE, target IoU"};
  int seeds = 3, first_seed = 1, steps = 1000, downsample = 2, width = 320, height = 240, threads = 2;
  double voxel = 0.005, hfov_deg = 90, split_sigma_mm = 0, opacity_reset_value = 0.01;
  int opacity_reset_at = 0;
  std::string out_dir = "out/map_bench";
  app.add_option("--seeds", seeds, "number of pile scenes")->check(agdds::cli::Range(1, 100));
  app.add_option("--first-seed", first_seed, "seed of the first scene");
  app.add_option("--steps-per-view", steps, "training steps after each new view")->check(agdds::cli::Range(0, 100000));
  app.add_option("--downsample", downsample, "train at 1/N of the camera resolution")->check(agdds::cli::Range(1, 8));
  app.add_option("--width", width, "camera width (px)")->check(agdds::cli::Range(16, 1024));
  app.add_option("--height", height, "camera height (px)")->check(agdds::cli::Range(16, 1024));
  app.add_option("--hfov-deg", hfov_deg, "camera horizontal field of view (degrees; arm_sim's default camera: 90)")
      ->check(agdds::cli::Range(20.0, 120.0));
  app.add_option("--threads", threads, "renderer threads")->check(agdds::cli::Range(1, 64));
  app.add_option("--voxel-m", voxel, "initialisation voxel size (m)")->check(agdds::cli::Range(0.001, 0.1));
  app.add_option("--split-sigma-mm", split_sigma_mm,
                 "densification splits (rather than clones) Gaussians larger than this sigma (mm); 0: never (the default)")
      ->check(agdds::cli::Range(0.0, 100.0));
  app.add_option("--opacity-reset-at", opacity_reset_at,
                 "lower every opacity to --opacity-reset-value after this many steps of each view's fit (3DGS's opacity "
                 "reset); 0: never (the default)")
      ->check(agdds::cli::Range(0, 100000));
  app.add_option("--opacity-reset-value", opacity_reset_value, "the opacity of --opacity-reset-at")
      ->check(agdds::cli::Range(0.006, 0.99))->capture_default_str();
  app.add_option("--out-dir", out_dir, "where results.json and the PNGs go");
  AGDDS_CLI_PARSE(app, argc, argv);
  std::filesystem::create_directories(out_dir);

  const camera::PinholeCamera camera = camera::PinholeCamera::from_horizontal_fov(width, height, hfov_deg * M_PI / 180);
  mapping::MappingSettings ms;
  ms.steps_per_view = steps;
  ms.trainer.thread_count = threads;
  ms.init.voxel_size_m = voxel;
  ms.trainer.split_sigma_m = split_sigma_mm / 1000;
  ms.opacity_reset_at = opacity_reset_at;
  ms.trainer.opacity_reset_value = opacity_reset_value;
  if (const std::string why = ms.validate(); !why.empty()) {
    std::fprintf(stderr, "map_bench: %s (--opacity-reset-at must be below --steps-per-view)\n", why.c_str());
    return 2;
  }
  msg_convert::FrameConversionSettings conv;
  conv.downsample = downsample;

  nlohmann::json results = nlohmann::json::array();
  std::printf("| seed | views | Gaussians | target px, newest view (camera / training) | held-out PSNR (dB) | depth MAE (mm) "
              "| target IoU | target Gaussians (median sigma, mm) | to surface p50 / p90 (mm) | surface to map p50 / p90 (mm) | training (s) | steps/s |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::fflush(stdout);
  struct Row { int views; double psnr, to_surface_p50, to_surface_p90, to_map_p50, to_map_p90, camera_px, training_px; };
  std::vector<Row> rows;
  int holding_views = 0, holding_candidates = 0, total_views = 0, total_candidates = 0;
  for (int s = first_seed; s < first_seed + seeds; ++s) {
    arm_sim::SceneOptions so;
    so.cache_dir = arm_sim::default_scene_cache_dir();
    const arm_sim::Scene scene = arm_sim::generate_pile_scene(static_cast<std::uint64_t>(s), so);
    const arm_sim::SceneObject& target = scene.object(scene.target_id);
    const Eigen::Vector3d centre = target.world_T_object.translation();
    robot::TriangleMesh target_mesh;  // the true surface, in the world frame
    target_mesh.append(target.model.render_mesh, target.world_T_object);
    // The orchestrator's fixed views, two more from the other sides, and a held-out view between.
    std::vector<geometry::Pose> poses = views::fixed_views(centre, 0.40, 35 * M_PI / 180, {M_PI / 2, 3 * M_PI / 2});
    poses.push_back(views::sphere_view(centre, 0.45, 45 * M_PI / 180, M_PI));
    poses.push_back(views::sphere_view(centre, 0.35, 30 * M_PI / 180, 0.25 * M_PI));
    const geometry::Pose held_out_pose = views::sphere_view(centre, 0.42, 40 * M_PI / 180, 1.25 * M_PI);
    // Does the camera hold the target and every object within 10 cm of it, whole? In the views
    // trained on and in the reference candidate views (what view selection chooses from).
    std::vector<robot::TriangleMesh> near_target;
    for (const arm_sim::SceneObject& o : scene.objects)
      if ((o.world_T_object.translation() - centre).norm() <= 0.10) {
        near_target.emplace_back();
        near_target.back().append(o.model.render_mesh, o.world_T_object);
      }
    auto holds_neighbourhood = [&](const geometry::Pose& pose) {
      return std::all_of(near_target.begin(), near_target.end(),
                         [&](const robot::TriangleMesh& m) { return map_bench::mesh_in_frame(m, camera, pose); });
    };
    std::mt19937 candidate_rng(static_cast<std::uint32_t>(s));
    const std::vector<geometry::Pose> candidates = views::sample_candidate_views(centre, 192, candidate_rng);
    const int views_holding = static_cast<int>(std::count_if(poses.begin(), poses.end(), holds_neighbourhood));
    const int candidates_holding = static_cast<int>(std::count_if(candidates.begin(), candidates.end(), holds_neighbourhood));
    holding_views += views_holding;
    holding_candidates += candidates_holding;
    total_views += static_cast<int>(poses.size());
    total_candidates += static_cast<int>(candidates.size());
    std::fprintf(stderr, "seed %d: %zu objects within 10 cm of the target; wholly in frame in %d of %zu views, %d of %zu candidates\n",
                 s, near_target.size(), views_holding, poses.size(), candidates_holding, candidates.size());
    auto convert = [&](const frames::RgbdFrame& frame, const geometry::Pose& pose,
                       const msg_convert::FrameConversionSettings& how) {
      const msg::RgbdFrame m = msg_convert::to_frame_msg(frame, camera, pose);
      return msg_convert::to_training_frame(m, how).value();  // throws with the reason
    };
    // The held-out view at the camera's own resolution (what a user compares with) and at the
    // training resolution.
    msg_convert::FrameConversionSettings full = conv;
    full.downsample = 1;
    const frames::RgbdFrame held_out_frame = arm_sim::render_scene(scene, camera, held_out_pose);
    const mapping::TrainingFrame held_out = convert(held_out_frame, held_out_pose, full),
                                 held_out_train = convert(held_out_frame, held_out_pose, conv);
    mapping::MappingSession session("bench", ms);
    double train_s = 0;
    splat::RenderImages img;
    std::vector<frames::RgbdFrame> seen_frames;
    seen_frames.reserve(poses.size());  // SeenView keeps pointers into it
    std::vector<map_bench::SeenView> seen;
    for (std::size_t v = 0; v < poses.size(); ++v) {
      seen_frames.push_back(arm_sim::render_scene(scene, camera, poses[v]));
      seen.push_back({camera, poses[v], &seen_frames.back()});
      const mapping::TrainingFrame frame = convert(seen_frames.back(), poses[v], conv);
      const int camera_px = target_pixels(seen_frames.back().target_mask), training_px = target_pixels(frame.target_mask);
      const std::string why = session.add_view(static_cast<std::uint32_t>(v), frame);
      if (!why.empty()) throw std::runtime_error("view refused: " + why);
      if (!session.ready_to_train()) continue;
      const auto t0 = Clock::now();
      const auto version = session.train([&](int step, int total, double loss, int n) {
        if (step % 250 == 0 || step == total)
          std::fprintf(stderr, "seed %d view %zu: step %d/%d loss %.4f gaussians %d\n", s, v + 1, step, total, loss, n);
      });
      train_s += std::chrono::duration<double>(Clock::now() - t0).count();
      const int views = static_cast<int>(v + 1);
      const Quality at_train = evaluate(version->map, held_out_train, threads, img);
      Quality q = evaluate(version->map, held_out, threads, img);
      q.train_s = train_s;
      q.steps = version->total_steps;
      const std::vector<Eigen::Vector3d> surface =
          map_bench::seen_surface_points(target_mesh, seen, 20000, static_cast<std::uint64_t>(s));
      const map_bench::TargetFidelity f = map_bench::target_fidelity(version->map, target_mesh, surface);
      std::printf("| %d | %d | %d | %d / %d | %.2f | %.2f | %.3f | %d (%.1f) | %.1f / %.1f | %.1f / %.1f | %.1f | %.0f |\n", s, views,
                  q.gaussians, camera_px, training_px, q.psnr_db, 1000 * q.depth_mae_m, q.target_iou, f.target_gaussians,
                  1000 * f.target_sigma_median_m,
                  1000 * f.map_to_surface.median_m, 1000 * f.map_to_surface.p90_m, 1000 * f.surface_to_map.median_m,
                  1000 * f.surface_to_map.p90_m, q.train_s, q.steps / std::max(1e-9, q.train_s));
      std::fflush(stdout);
      rows.push_back({views, q.psnr_db, f.map_to_surface.median_m, f.map_to_surface.p90_m, f.surface_to_map.median_m,
                      f.surface_to_map.p90_m, static_cast<double>(camera_px), static_cast<double>(training_px)});
      auto stats_json = [](const map_bench::DistanceStats& d) {
        return nlohmann::json{{"count", d.count}, {"median_m", d.median_m}, {"p90_m", d.p90_m}};
      };
      results.push_back({{"seed", s}, {"views", views}, {"gaussians", q.gaussians}, {"psnr_db", q.psnr_db},
                         {"depth_mae_m", q.depth_mae_m}, {"target_iou", q.target_iou}, {"train_s", q.train_s},
                         {"steps", q.steps}, {"width", held_out.camera.width}, {"height", held_out.camera.height},
                         {"newest_view_target_pixels", {{"camera", camera_px}, {"training", training_px}}},
                         {"target_fidelity",
                          {{"target_gaussians", f.target_gaussians}, {"target_sigma_median_m", f.target_sigma_median_m},
                           {"seen_surface_points", f.visible_surface_points},
                           {"map_to_surface", stats_json(f.map_to_surface)}, {"surface_to_map", stats_json(f.surface_to_map)}}},
                         {"at_training_resolution",
                          {{"width", held_out_train.camera.width}, {"height", held_out_train.camera.height},
                           {"psnr_db", at_train.psnr_db}, {"depth_mae_m", at_train.depth_mae_m},
                           {"target_iou", at_train.target_iou}}}});
      if (views != 2 && views != 4) continue;
      const image_io::RgbImage row = frames::camera_vs_map_row(held_out, img, "held-out");
      image_io::write_png(out_dir + "/seed" + std::to_string(s) + "_views" + std::to_string(views) + ".png", row);
    }
  }
  // Over the seeds: the median of each seed's figure, per number of views.
  std::printf("\nSummary over %d seeds (camera %dx%d, %.0f deg, training 1/%d, %d steps per view, split above %.1f mm): median "
              "over the seeds\n\n",
              seeds, width, height, hfov_deg, downsample, steps, split_sigma_mm);
  std::printf("| views | target px per view (camera / training) | held-out PSNR (dB) | to surface p50 / p90 (mm) | surface to map p50 / p90 (mm) |\n");
  std::printf("|---|---|---|---|---|\n");
  nlohmann::json summary = nlohmann::json::array();
  for (int views = 2; views <= static_cast<int>(4); ++views) {
    auto med = [&](double Row::*field) {
      std::vector<double> v;
      for (const Row& r : rows)
        if (r.views == views) v.push_back(r.*field);
      return map_bench::distance_stats(v).median_m;
    };
    std::printf("| %d | %.0f / %.0f | %.2f | %.1f / %.1f | %.1f / %.1f |\n", views, med(&Row::camera_px), med(&Row::training_px),
                med(&Row::psnr), 1000 * med(&Row::to_surface_p50), 1000 * med(&Row::to_surface_p90),
                1000 * med(&Row::to_map_p50), 1000 * med(&Row::to_map_p90));
    summary.push_back({{"views", views}, {"target_pixels_camera", med(&Row::camera_px)},
                       {"target_pixels_training", med(&Row::training_px)}, {"psnr_db", med(&Row::psnr)},
                       {"map_to_surface_median_m", med(&Row::to_surface_p50)}, {"map_to_surface_p90_m", med(&Row::to_surface_p90)},
                       {"surface_to_map_median_m", med(&Row::to_map_p50)}, {"surface_to_map_p90_m", med(&Row::to_map_p90)}});
  }
  std::printf("\nThe target and every object within 10 cm of it wholly in the frame: %d of %d training views, %d of %d "
              "candidate views (192 per seed)\n",
              holding_views, total_views, holding_candidates, total_candidates);
  results = {{"settings", {{"width", width}, {"height", height}, {"hfov_deg", hfov_deg}, {"downsample", downsample}, {"split_sigma_mm", split_sigma_mm}, {"steps_per_view", steps},
                           {"opacity_reset_at", opacity_reset_at}, {"opacity_reset_value", opacity_reset_value},
                           {"first_seed", first_seed}, {"seeds", seeds}}},
             {"episodes", results},
             {"summary", summary},
             {"neighbourhood_in_frame", {{"training_views", holding_views}, {"of_training_views", total_views},
                                         {"candidate_views", holding_candidates}, {"of_candidate_views", total_candidates}}}};
  std::ofstream(out_dir + "/results.json") << results.dump(2) << "\n";
  std::fprintf(stderr, "wrote %s/results.json and PNGs\n", out_dir.c_str());
  return 0;
}
