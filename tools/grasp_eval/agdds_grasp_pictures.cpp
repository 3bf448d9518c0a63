// agdds_grasp_pictures: grasps sampled by a weights file on a map, drawn as gripper wireframes
// coloured by p_S (with a colour bar) over a picture of the scene, one PNG.
//  - a 3DGS .ply (as mapping_service --export-dir writes): drawn over the map rendered by
//    SplatRenderer from the chosen camera;
//    agdds_grasp_pictures --model m.agm --ply map_v2.ply -o grasps.png
//  - a stored dataset map (shard + seed + views): drawn over arm_sim's rendering of the seed's
//    scene, regenerated as the dataset tool makes it;
//    agdds_grasp_pictures --model m.agm --shard data/grasp_dataset/shard_000000_000025.zst --seed 9 --views 4 -o g.png
// The camera: --eye / --look-at in the world, or by default --eye-offset from the target centre
// looking at it.

#include "agdds/cli/cli.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "agdds/arm_sim/scene_rendering.hpp"
#include "agdds/grasp/gripper.hpp"
#include "agdds/grasp/se3_noise.hpp"
#include "agdds/image_io/image_io.hpp"
#include "agdds/inference/grasp_model_file.hpp"
#include "agdds/inference/grasp_sampling.hpp"
#include "agdds/splat/ply_io.hpp"
#include "agdds/splat/splat_renderer.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "grasp_dataset_io.hpp"
#include "grasp_dataset_scene.hpp"
#include "agdds/grasp_eval/grasp_drawing.hpp"

namespace agdds {
namespace {

using geometry::Pose;

int run(int argc, char** argv) {
  agdds::cli::App app{"Sampled grasps drawn as grippers coloured by p_S over a rendered view of the map or the dataset scene"};
  std::string model_path, ply, shard, out = "grasps.png";
  std::uint64_t scene_seed = 0, seed = 1;
  int views = 4, samples = 128, steps = 100, fit_steps = 50, top = 32, width = 640, height = 480, threads = 2;
  double hfov_deg = 70.0;
  std::vector<double> eye, look, eye_offset{-0.30, -0.30, 0.30};
  app.add_option("--model", model_path, "weights file")->required()->check(agdds::cli::ExistingFile);
  app.add_option("--ply", ply, "3DGS map (.ply)")->check(agdds::cli::ExistingFile);
  app.add_option("--shard", shard, "dataset shard holding the scene (with --seed, --views)")->check(agdds::cli::ExistingFile);
  app.add_option("--seed", scene_seed, "scene seed in the shard");
  app.add_option("--views", views, "the stored map after this many views")->check(agdds::cli::Range(2, 5));
  app.add_option("--samples", samples, "Langevin grasps")->check(agdds::cli::Range(1, 100000));
  app.add_option("--steps", steps, "annealed Langevin steps")->check(agdds::cli::Range(1, 100000));
  app.add_option("--fit-steps", fit_steps, "noise-free fit steps")->check(agdds::cli::Range(0, 100000));
  app.add_option("--sample-seed", seed, "sampling seed");
  bool labelled = false;
  app.add_flag("--labelled", labelled, "with --shard: draw the scene's labelled successful grasps (at their stored opening) instead of samples, coloured by the model's p_S");
  app.add_option("--top", top, "draw only the TOP highest-p_S grasps (0 = all)")->check(agdds::cli::Range(0, 100000));
  app.add_option("--eye", eye, "camera position x,y,z (m, world)")->delimiter(',')->expected(3);
  app.add_option("--look-at", look, "point the optical axis passes through (default: the target centre)")->delimiter(',')->expected(3);
  app.add_option("--eye-offset", eye_offset, "camera position relative to the target centre when --eye is not given")
      ->delimiter(',')->expected(3);
  app.add_option("--width", width)->check(agdds::cli::Range(32, 4096));
  app.add_option("--height", height)->check(agdds::cli::Range(32, 4096));
  app.add_option("--hfov-deg", hfov_deg, "horizontal field of view")->check(agdds::cli::Range(5.0, 170.0));
  app.add_option("--threads", threads)->check(agdds::cli::Range(1, 64));
  app.add_option("-o,--out", out, "PNG to write (its folder is created if missing)");
  AGDDS_CLI_PARSE(app, argc, argv);
  if (ply.empty() == shard.empty()) throw std::runtime_error("give exactly one of --ply and --shard");
  // The PNG's folder is made before the sampling, so a typo in -o fails (or is made) at once.
  if (const std::filesystem::path parent = std::filesystem::path(out).parent_path(); !parent.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) throw std::runtime_error("cannot create the folder " + parent.string() + " of -o " + out + ": " + ec.message());
  }

  const inference::GraspModelFile file = inference::load_grasp_model(model_path);
  inference::MapPointSet points;
  splat::GaussianMap map;
  nlohmann::json record;
  std::string what;
  if (!ply.empty()) {
    map = splat::read_3dgs_ply(ply);
    points = inference::extract_map_points(map).value();  // throws with the reason
    what = ply;
  } else {
    for (nlohmann::json& r : grasp_dataset::read_shard(shard))
      if (r.value("type", "") == "scene" && r.value("seed", std::uint64_t(-1)) == scene_seed) record = std::move(r);
    if (record.is_null() || !record.contains("maps")) throw std::runtime_error("no usable scene record with seed " + std::to_string(scene_seed));
    const nlohmann::json* stored = nullptr;
    for (const auto& m : record.at("maps"))
      if (m.at("views").get<int>() == views) stored = &m;
    if (!stored) throw std::runtime_error("seed " + std::to_string(scene_seed) + " has no map after " + std::to_string(views) + " views");
    points = grasp_dataset::scene_points_from_stored_map(grasp_dataset::decode_map_points(stored->at("points"))).value();
    what = "seed " + std::to_string(scene_seed) + ", " + std::to_string(views) + " views";
  }

  splat::ThreadPool pool(threads);
  const inference::ScenePointIndex index = file.model.make_index(points.points);
  inference::LangevinSettings ls;
  ls.sample_count = samples, ls.annealed_steps = steps, ls.fit_steps = fit_steps, ls.seed = seed;
  std::vector<Pose> centre_T_tcp;
  std::vector<double> openings_m;
  if (labelled) {
    if (shard.empty()) throw std::runtime_error("--labelled needs --shard");
    for (const auto& g : record.at("grasps")) {
      if (g.at("outcome").get<std::string>() != "success") continue;
      Pose p = grasp_dataset::pose_from_json(g.at("world_T_tcp"));
      p.translation() -= points.points.centre_world;
      centre_T_tcp.push_back(p);
      openings_m.push_back(g.value("opening_m", 2 * grasp::PandaLikeGripper::kFingerStrokeM));
    }
    samples = static_cast<int>(centre_T_tcp.size());
  } else {
    centre_T_tcp = inference::sample_grasps(file.model, index, ls, pool).grasps;
    openings_m.assign(centre_T_tcp.size(), 2 * grasp::PandaLikeGripper::kFingerStrokeM);
  }
  const auto evaluated = inference::evaluate_batch(file.model, index, centre_T_tcp,
                                                   inference::langevin_sigma(ls.min_phase, ls.sigma_base), false, pool);
  std::vector<grasp_eval::GraspDrawing> grasps;
  for (std::size_t i = 0; i < centre_T_tcp.size(); ++i) {
    Pose g = centre_T_tcp[i];
    g.translation() += points.points.centre_world;
    grasps.push_back({g, openings_m[i], evaluated[i].head.p_success});
  }
  std::stable_sort(grasps.begin(), grasps.end(), [](const auto& a, const auto& b) { return a.p_success > b.p_success; });
  if (top > 0 && static_cast<int>(grasps.size()) > top) grasps.resize(top);

  const Eigen::Vector3d centre = points.points.centre_world;
  const Eigen::Vector3d target = look.empty() ? centre : Eigen::Vector3d(look[0], look[1], look[2]);
  const Eigen::Vector3d camera_at =
      eye.empty() ? Eigen::Vector3d(centre + Eigen::Vector3d(eye_offset[0], eye_offset[1], eye_offset[2])) : Eigen::Vector3d(eye[0], eye[1], eye[2]);
  if ((camera_at - target).norm() < 1e-6) throw std::runtime_error("the camera and the point it looks at coincide");
  const camera::PinholeCamera cam = camera::PinholeCamera::from_horizontal_fov(width, height, hfov_deg * M_PI / 180);
  const Pose world_T_camera = geometry::look_at(camera_at, target);

  image_io::RgbImage background;
  if (!ply.empty()) {
    splat::SplatRenderer renderer(splat::RenderSettings{threads});
    splat::RenderImages img;
    renderer.render(map, cam, world_T_camera, img);
    std::vector<float> rgb(img.rgb.size());
    for (int i = 0; i < img.pixel_count(); ++i)
      for (int c = 0; c < 3; ++c) rgb[3 * i + c] = img.rgb[3 * i + c] + (1.0f - img.alpha[i]) * 0.85f;  // over light grey
    background = image_io::from_unit_floats(width, height, rgb.data(), 3);
  } else {
    const arm_sim::Scene scene = grasp_dataset::generate_dataset_scene(scene_seed);
    if (std::to_string(scene.pose_hash()) != record.value("pose_hash", std::string()))
      std::fprintf(stderr, "warning: the regenerated scene differs from the record (pose hash); the picture shows the regenerated one\n");
    const arm_sim::RgbdFrame frame = arm_sim::render_scene(scene, cam, world_T_camera);
    background = {frame.width, frame.height, frame.rgb};
  }
  char caption[256];
  std::snprintf(caption, sizeof(caption), "%s | %s head | %zu of %d %s, best p_S %.2f", what.c_str(),
                inference::to_string(file.model.architecture().head), grasps.size(), samples,
                labelled ? "labelled successes" : "sampled grasps", grasps.empty() ? 0.0 : grasps.front().p_success);
  image_io::write_png(out, grasp_eval::draw_grasps(background, cam, world_T_camera, grasps, caption));
  std::printf("%s: %zu grasps drawn (best p_S %.3f) -> %s\n", what.c_str(), grasps.size(),
              grasps.empty() ? 0.0 : grasps.front().p_success, out.c_str());
  return 0;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  try {
    return agdds::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_grasp_pictures: %s\n", e.what());
    return 1;
  }
}
