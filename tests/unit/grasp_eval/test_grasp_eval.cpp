// tools/grasp_eval: AP and ECE against hand-computed values, the grasp set distances on constructed
// grasps, the stored-map -> ScenePoints conversion, and agdds_eval_grasp_model / agdds_grasp_pictures
// as processes on a tiny synthetic shard with randomly initialised weights files; and
// agdds_label_resolution on labels made by the trial itself.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <unistd.h>

#include "agdds/arm_sim/grasp_precheck.hpp"
#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/robot/robot_description.hpp"
#include "agdds/grasp/gripper.hpp"
#include "agdds/inference/grasp_model_file.hpp"
#include "agdds/splat/ply_io.hpp"
#include "grasp_dataset_io.hpp"
#include "grasp_dataset_scene.hpp"
#include "agdds/grasp_eval/grasp_eval_metrics.hpp"

namespace agdds::grasp_eval {
namespace {

using nlohmann::json;
using geometry::Pose;

Pose pose(const Eigen::Vector3d& axis_angle, const Eigen::Vector3d& t) {
  Pose p = Pose::Identity();
  p.linear() = geometry::so3_exp(axis_angle);
  p.translation() = t;
  return p;
}

TEST(AveragePrecision, GivenRankedScoresThenPrecisionAtEachPositiveIsAveraged) {
  // Ranks: + (P 1/1), -, + (P 2/3), -: AP = (1 + 2/3) / 2.
  EXPECT_NEAR(average_precision({0.9, 0.8, 0.7, 0.6}, {true, false, true, false}), 5.0 / 6.0, 1e-12);
  // Order of the input does not matter.
  EXPECT_NEAR(average_precision({0.6, 0.7, 0.8, 0.9}, {false, true, false, true}), 5.0 / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(average_precision({0.2, 0.9}, {false, true}), 1.0);
  // A tie is one threshold: {0.5, 0.5} gives R 1/2 at P 1/2, then 0.2 gives R 1 at P 2/3.
  EXPECT_NEAR(average_precision({0.5, 0.5, 0.2}, {true, false, true}), 0.25 + 1.0 / 3.0, 1e-12);
  EXPECT_TRUE(std::isnan(average_precision({0.5, 0.4}, {false, false})));
  EXPECT_THROW(average_precision({0.5}, {true, false}), std::invalid_argument);
}

TEST(RocAuc, GivenScoresThenItIsTheShareOfPositiveNegativePairsRankedRightTiesHalf) {
  // Pairs (positive, negative): 0.9 beats 0.5 and 0.1; 0.5 ties 0.5 and beats 0.1 -> (2 + 1.5) / 4.
  EXPECT_DOUBLE_EQ(roc_auc({0.9, 0.5, 0.5, 0.1}, {true, true, false, false}), 3.5 / 4);
  EXPECT_DOUBLE_EQ(roc_auc({0.2, 0.8}, {true, false}), 0.0);
  EXPECT_DOUBLE_EQ(roc_auc({0.7, 0.7, 0.7}, {true, false, true}), 0.5) << "all tied: no ranking";
  EXPECT_DOUBLE_EQ(roc_auc({0.3, 0.1, 0.2, 0.9, 0.6}, {false, false, true, true, false}), 4.0 / 6);
  EXPECT_TRUE(std::isnan(roc_auc({0.4, 0.6}, {true, true})));
  EXPECT_TRUE(std::isnan(roc_auc({}, {})));
  EXPECT_THROW(roc_auc({0.1}, {}), std::invalid_argument);
}

TEST(Calibration, GivenFourGraspsThenBinsAndEceAreTheHandComputedOnes) {
  // 15 bins: 0.05 -> bin 0 (conf 0.05, acc 0), 0.1 -> bin 1 (conf 0.1, acc 1),
  // 0.95 and 0.96 -> bin 14 (conf 0.955, acc 1). ECE = 0.05/4 + 0.9/4 + 2 x 0.045/4 = 0.26.
  const Calibration c = calibrate({0.05, 0.1, 0.95, 0.96}, {false, true, true, true});
  ASSERT_EQ(c.bins.size(), 15u);
  EXPECT_EQ(c.count, 4);
  EXPECT_EQ(c.bins[0].count, 1);
  EXPECT_EQ(c.bins[1].count, 1);
  EXPECT_EQ(c.bins[14].count, 2);
  EXPECT_NEAR(c.bins[14].mean_confidence, 0.955, 1e-12);
  EXPECT_DOUBLE_EQ(c.bins[14].accuracy, 1.0);
  EXPECT_NEAR(c.expected_calibration_error, 0.26, 1e-12);
  // p = 1 falls in the last bin; a perfectly calibrated bin contributes nothing.
  const Calibration one = calibrate({1.0, 0.5, 0.5}, {true, true, false});
  EXPECT_EQ(one.bins[14].count, 1);
  EXPECT_EQ(one.bins[7].count, 2);
  EXPECT_NEAR(one.expected_calibration_error, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(calibrate({}, {}).expected_calibration_error));
  EXPECT_THROW(calibrate({1.5}, {true}), std::invalid_argument);
}

TEST(GraspDistances, GivenConstructedGraspsThenAnglesAndTranslationsAreExact) {
  const Pose a = Pose::Identity();
  const Pose b = pose({30 * M_PI / 180, 0, 0}, {0.02, 0, 0});
  EXPECT_NEAR(grasp_angle_deg(a, b), 30.0, 1e-9);
  EXPECT_NEAR(grasp_translation_cm(a, b), 2.0, 1e-9);
  // The half turn about the approach axis (z) is the same grasp; 170 degrees about z is 10 away.
  EXPECT_NEAR(grasp_angle_deg(a, pose({0, 0, M_PI}, Eigen::Vector3d::Zero())), 0.0, 1e-6);
  EXPECT_NEAR(grasp_angle_deg(a, pose({0, 0, 170 * M_PI / 180}, Eigen::Vector3d::Zero())), 10.0, 1e-9);
  // About x a half turn is a different grasp.
  EXPECT_NEAR(grasp_angle_deg(a, pose({M_PI, 0, 0}, Eigen::Vector3d::Zero())), 180.0, 1e-6);

  // Samples {a, b}, labels {c}: nearest per metric. c: 10 deg about y at (0, 0.03, 0).
  const Pose c = pose({0, 10 * M_PI / 180, 0}, {0, 0.03, 0});
  const SetDistance acc = mean_nearest_distance({a, b}, {c});
  // a-c: 10 deg, 3 cm; b-c: angle of Rx(30)^T Ry(10), sqrt(2^2 + 3^2) cm.
  const double bc = geometry::rotation_distance_rad(b, c) * 180 / M_PI;
  EXPECT_NEAR(acc.angle_deg, (10.0 + bc) / 2, 1e-9);
  EXPECT_NEAR(acc.translation_cm, (3.0 + std::sqrt(13.0)) / 2, 1e-9);
  // Recall: c to the nearest of {a, b}: 10 deg (a), 3 cm (a).
  const SetDistance rec = mean_nearest_distance({c}, {a, b});
  EXPECT_NEAR(rec.angle_deg, 10.0, 1e-9);
  EXPECT_NEAR(rec.translation_cm, 3.0, 1e-9);
  EXPECT_TRUE(std::isnan(mean_nearest_distance({}, {a}).angle_deg));
}

/// A seed of the test split whose scene is a single object (quick to regenerate and to trial).
std::uint64_t single_object_test_seed() {
  for (std::uint64_t s = 9;; s += 10)
    if (grasp_dataset::scene_choice(s).kind == "single") return s;
}

/// A stored map: 300 target points on a 3 cm sphere around `centre`, 200 background points on the table below.
grasp_dataset::MapPoints synthetic_map(const Eigen::Vector3d& centre) {
  grasp_dataset::MapPoints m;
  m.origin_world = centre;
  std::mt19937 rng(5);
  std::normal_distribution<float> n01(0, 1);
  std::uniform_real_distribution<float> u(-0.08f, 0.08f);
  m.offsets_m.resize(3, 500);
  for (int i = 0; i < 500; ++i) {
    if (i < 300) {
      m.offsets_m.col(i) = 0.03f * Eigen::Vector3f(n01(rng), n01(rng), n01(rng)).normalized();
      m.target_prob.push_back(0.95f);
    } else {
      m.offsets_m.col(i) = Eigen::Vector3f(u(rng), u(rng), static_cast<float>(-centre.z()) + 0.001f);
      m.target_prob.push_back(0.02f);
    }
    m.opacity.push_back(0.9f);
  }
  return m;
}

TEST(StoredMap, GivenStoredPointsThenScenePointsAreTheOpaqueTargetAndBackgroundMeans) {
  const Eigen::Vector3d centre(0.5, 0.0, 0.05);
  grasp_dataset::MapPoints m = synthetic_map(centre);
  m.opacity[0] = 0.1f;  // below min_opacity: never selected
  const grasp_dataset::MapPoints stored = grasp_dataset::decode_map_points(grasp_dataset::encode_map_points(m));
  const Expected<inference::MapPointSet> got = grasp_dataset::scene_points_from_stored_map(stored);
  ASSERT_TRUE(got) << got.failure().reason;
  const inference::MapPointSet& set = *got;
  EXPECT_GT(set.points.target.cols(), 100);
  EXPECT_GT(set.points.background.cols(), 50);
  EXPECT_LT((set.points.centre_world - centre).norm(), 0.005);
  for (int idx : set.target_index) EXPECT_NE(idx, 0);
  for (int k = 0; k < set.points.target.cols(); ++k)  // on the 3 cm sphere (quantised to 0.1 mm)
    EXPECT_NEAR((set.points.target.col(k) + set.points.centre_world - centre).norm(), 0.03, 1e-3);
  // No target Gaussian: a reason, not a crash.
  for (float& p : m.target_prob) p = 0.1f;
  const Expected<inference::MapPointSet> none = grasp_dataset::scene_points_from_stored_map(m);
  ASSERT_FALSE(none);
  EXPECT_FALSE(none.failure().reason.empty());
}

class EvalTool : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() / ("agdds_grasp_eval_" + std::to_string(static_cast<long>(::getpid())));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::filesystem::path dir;
};

int run_command(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// A shard with one test-split record of the single-object test scene (two synthetic maps, five
/// labelled grasps) and one training record; returns the test record.
json write_tiny_shard(const std::string& shard) {
  const std::uint64_t seed = single_object_test_seed();
  const arm_sim::Scene scene = grasp_dataset::generate_dataset_scene(seed);
  const auto& target = scene.object(scene.target_id);
  const Eigen::Vector3d centre = target.world_T_object * target.model.bounds_centre_m;
  grasp_dataset::append_record(shard, {{"type", "header"}, {"tool", "test"}});
  json maps = json::array();
  for (int views : {2, 3}) maps.push_back({{"views", views}, {"points", grasp_dataset::encode_map_points(synthetic_map(centre))}});
  json grasps = json::array();
  const char* outcomes[] = {"success", "fail", "drop", "success", "fail"};
  for (int i = 0; i < 5; ++i) {
    const Pose g = grasp::make_tcp_frame(centre + Eigen::Vector3d(0.0, 0.0, 0.01 * i), -Eigen::Vector3d::UnitZ(),
                                         i % 2 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
    grasps.push_back({{"world_T_tcp", grasp_dataset::pose_json(g)}, {"outcome", outcomes[i]}});
  }
  const json test_record = {{"type", "scene"}, {"seed", seed}, {"split", "test"}, {"kind", "single"},
                             {"objects", 1}, {"pose_hash", std::to_string(scene.pose_hash())},
                             {"maps", maps}, {"grasps", grasps}};
  grasp_dataset::append_record(shard, test_record);
  // A training record is not evaluated.
  grasp_dataset::append_record(shard, {{"type", "scene"}, {"seed", 10}, {"split", "train"}, {"maps", maps}, {"grasps", grasps}});
  return test_record;
}

int count_sampled_records(const std::string& path) {
  int n = 0;
  for (const json& rec : grasp_dataset::read_shard(path)) n += rec.value("type", "") == "sampled";
  return n;
}

TEST_F(EvalTool, GivenExportLabelsThenARerunSkipsTheScenesThatModelExportedAndAnotherModelDoesNot) {
  const std::string shard = (dir / "shard_test.zst").string();
  write_tiny_shard(shard);
  inference::GraspEnergyArchitecture arch;
  arch.hidden_units = 16;
  const std::string first = (dir / "first.agm").string(), second = (dir / "second.agm").string();
  inference::save_grasp_model(first, inference::GraspEnergyModel(arch, 3), "hash-first", "test");
  inference::save_grasp_model(second, inference::GraspEnergyModel(arch, 4), "hash-second", "test");
  const std::string exported = (dir / "sampled.zst").string(), log = (dir / "log.txt").string();
  auto run = [&](const std::string& model) {
    return run_command(std::string(AGDDS_BIN_EVAL_GRASP_MODEL) + " --model " + model + " --shards " + shard +
                       " --views 2 --samples 6 --steps 3 --fit-steps 1 --trials-per-map 1 --threads 1 --export-labels " +
                       exported + " --out-dir " + (dir / "eval").string() + " > " + log + " 2>&1");
  };
  ASSERT_EQ(run(first), 0) << std::ifstream(log).rdbuf();
  ASSERT_EQ(count_sampled_records(exported), 1);
  const auto records = grasp_dataset::read_shard(exported);
  const json& sampled = records.back();
  EXPECT_EQ(sampled.at("model_training_set_hash"), "hash-first");
  EXPECT_EQ(sampled.at("grasps").size(), 2u) << "one executed sample and the best one";

  // The same model again: nothing left to do, the file keeps its one record.
  ASSERT_EQ(run(first), 0) << std::ifstream(log).rdbuf();
  EXPECT_EQ(count_sampled_records(exported), 1);
  std::stringstream text;
  text << std::ifstream(log).rdbuf();
  EXPECT_NE(text.str().find("already in"), std::string::npos) << text.str();

  // A killed run's half-written record is cut away before appending.
  {
    std::ofstream(exported, std::ios::app | std::ios::binary) << std::string("\x28\xb5\x2f\xfd\x00", 5);
  }
  // Another model's samples of the same scene are new data.
  ASSERT_EQ(run(second), 0) << std::ifstream(log).rdbuf();
  EXPECT_EQ(count_sampled_records(exported), 2);
  EXPECT_EQ(grasp_dataset::read_shard(exported).back().at("model_training_set_hash"), "hash-second");
}

TEST_F(EvalTool, GivenATinyShardAndTwoRandomModelsThenEveryColumnIsWrittenForBothHeads) {
  const std::string shard = (dir / "shard_test.zst").string();
  const json test_record = write_tiny_shard(shard);
  const std::uint64_t seed = test_record.at("seed").get<std::uint64_t>();
  const arm_sim::Scene scene = grasp_dataset::generate_dataset_scene(seed);
  const auto& target = scene.object(scene.target_id);
  const Eigen::Vector3d centre = target.world_T_object * target.model.bounds_centre_m;

  inference::GraspEnergyArchitecture arch;
  arch.hidden_units = 16;
  const std::string unnormalized = (dir / "unnormalized.agm").string(), normalized = (dir / "normalized.agm").string();
  inference::save_grasp_model(unnormalized, inference::GraspEnergyModel(arch, 3), "test", "test");
  arch.head = inference::ProbabilityHead::kNormalized;
  inference::save_grasp_model(normalized, inference::GraspEnergyModel(arch, 3), "test", "test");

  const std::string out = (dir / "eval").string();
  const std::string command = std::string(AGDDS_BIN_EVAL_GRASP_MODEL) + " --model " + unnormalized + " --model " + normalized +
                              " --shards " + shard + " --views 2,3 --samples 8 --steps 5 --fit-steps 2 --trials-per-map 1" +
                              " --threads 1 --out-dir " + out + " > " + (dir / "log.txt").string() + " 2>&1";
  ASSERT_EQ(run_command(command), 0) << std::ifstream(dir / "log.txt").rdbuf();
  ASSERT_TRUE(std::filesystem::exists(out + "/eval.md"));
  ASSERT_TRUE(std::filesystem::exists(out + "/reliability.png"));
  const json r = json::parse(std::ifstream(out + "/eval.json"));
  ASSERT_EQ(r.at("scenes").size(), 1u);
  EXPECT_TRUE(r["scenes"][0].at("trials").get<bool>());
  ASSERT_EQ(r.at("rows").size(), 2u);
  EXPECT_EQ(r["rows"][0].at("head"), "unnormalized");
  EXPECT_EQ(r["rows"][1].at("head"), "normalized");
  for (const json& row : r.at("rows")) {
    EXPECT_EQ(row.at("label_count").get<int>(), 10);  // 5 labels x 2 maps
    EXPECT_EQ(row.at("label_successes").get<int>(), 4);
    EXPECT_TRUE(row.at("label_ap").is_number());
    EXPECT_TRUE(row.at("label_ece").is_number());
    EXPECT_EQ(row.at("distance_maps").get<int>(), 2);
    EXPECT_GE(row.at("angle_acc_deg").get<double>(), 0.0);
    EXPECT_LE(row.at("angle_acc_deg").get<double>(), 180.0);
    EXPECT_GE(row.at("trans_rec_cm").get<double>(), 0.0);
    EXPECT_EQ(row.at("executed_count").get<int>(), 2);
    EXPECT_TRUE(row.at("executed_ece").is_number());
    EXPECT_EQ(row.at("best_grasp_by_views").at("2").at("trials").get<int>(), 1);
    EXPECT_EQ(row.at("best_grasp_by_views").at("3").at("trials").get<int>(), 1);
  }
  // Seeded: a second run gives the same figures.
  const std::string out2 = (dir / "eval2").string();
  std::string again = command;
  again.replace(again.find(out), out.size(), out2);
  ASSERT_EQ(run_command(again), 0);
  const json r2 = json::parse(std::ifstream(out2 + "/eval.json"));
  EXPECT_EQ(r2.at("rows"), r.at("rows"));

  // The same record in an extra shard counts whatever its split (here relabelled "train").
  const std::string extra = (dir / "extra.zst").string();
  json relabelled = test_record;
  relabelled["split"] = "train";
  grasp_dataset::append_record(extra, relabelled);
  const std::string out3 = (dir / "eval3").string();
  ASSERT_EQ(run_command(std::string(AGDDS_BIN_EVAL_GRASP_MODEL) + " --model " + unnormalized + " --shards " +
                        (dir / "missing").string() + " --extra-shards " + extra + " --views 2 --samples 4 --steps 3" +
                        " --fit-steps 1 --trials-per-map 0 --threads 1 --out-dir " + out3 + " > " +
                        (dir / "log4.txt").string() + " 2>&1"),
            1)
      << "a missing shard path fails when no extra seeds are given";
  ASSERT_EQ(run_command(std::string(AGDDS_BIN_EVAL_GRASP_MODEL) + " --model " + unnormalized + " --shards " + extra +
                        " --split none --extra-shards " + extra + " --views 2 --samples 4 --steps 3 --fit-steps 1" +
                        " --trials-per-map 0 --threads 1 --out-dir " + out3 + " > " + (dir / "log4.txt").string() + " 2>&1"),
            0)
      << std::ifstream(dir / "log4.txt").rdbuf();
  const json r3 = json::parse(std::ifstream(out3 + "/eval.json"));
  ASSERT_EQ(r3.at("scenes").size(), 1u);
  EXPECT_EQ(r3["rows"][0].at("label_count").get<int>(), 5);
  EXPECT_EQ(r3["rows"][0].at("best_grasp_by_views").at("2").at("trials").get<int>(), 1);

  // Pictures of the same stored map.
  // -o into a folder that does not exist yet: the tool makes it (it used to fail after the sampling).
  const std::string png = (dir / "missing" / "folder" / "grasps.png").string();
  ASSERT_EQ(run_command(std::string(AGDDS_BIN_GRASP_PICTURES) + " --model " + unnormalized + " --shard " + shard +
                        " --seed " + std::to_string(seed) + " --views 2 --samples 8 --steps 5 --fit-steps 2 --width 160" +
                        " --height 120 --threads 1 -o " + png + " > " + (dir / "log2.txt").string() + " 2>&1"),
            0)
      << std::ifstream(dir / "log2.txt").rdbuf();
  EXPECT_GT(std::filesystem::file_size(png), 1000u);

  // And of a 3DGS .ply: the synthetic map as Gaussians, rendered by the splat renderer.
  const grasp_dataset::MapPoints m = synthetic_map(centre);
  splat::GaussianMap map;
  map.set_zero(static_cast<int>(m.offsets_m.cols()));
  for (int i = 0; i < map.size(); ++i) {
    map.means.row(i) = (centre.cast<float>() + m.offsets_m.col(i)).transpose();
    map.log_scales(i) = std::log(0.004f);
    map.opacity_logits(i) = 2.0f;
    map.target_logits(i) = m.target_prob[i] > 0.5f ? 3.0f : -3.0f;
  }
  const std::string ply = (dir / "map.ply").string(), png2 = (dir / "grasps_ply.png").string();
  splat::write_3dgs_ply(ply, map);
  ASSERT_EQ(run_command(std::string(AGDDS_BIN_GRASP_PICTURES) + " --model " + normalized + " --ply " + ply +
                        " --samples 8 --steps 5 --fit-steps 2 --width 160 --height 120 --threads 1 -o " + png2 + " > " +
                        (dir / "log3.txt").string() + " 2>&1"),
            0)
      << std::ifstream(dir / "log3.txt").rdbuf();
  EXPECT_GT(std::filesystem::file_size(png2), 1000u);
}

}  // namespace
}  // namespace agdds::grasp_eval

namespace agdds::grasp_eval {
namespace {

// Labels made here the way the dataset makes them (pre-check, then the floating trial): the tool
// replays each one to the same outcome; unperturbed copies never flip and their local rate ranks
// the labels perfectly (AP 1); copies moved far flip, the same for 1 and 2 threads.
TEST_F(EvalTool, LabelResolutionReplaysTheLabelsAndItsFiguresDoNotDependOnThreads) {
  const std::uint64_t seed = single_object_test_seed();
  const arm_sim::Scene scene = grasp_dataset::generate_dataset_scene(seed);
  const auto& target = scene.object(scene.target_id);
  const Eigen::Vector3d centre = target.world_T_object * target.model.bounds_centre_m;
  const robot::RobotDescription robot = robot::parse_urdf_file(std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf");
  const arm_sim::GraspTrialOptions trial;
  const arm_sim::HandClearanceCheck precheck(scene, robot, trial);
  json grasps = json::array();
  int successes = 0;
  // Top-down grasps at the centre, then higher and higher above it (the last ones close on air).
  for (int i = 0; i < 4; ++i) {
    const Pose g = grasp::make_tcp_frame(centre + Eigen::Vector3d(0.0, 0.0, 0.03 * i), -Eigen::Vector3d::UnitZ(),
                                         Eigen::Vector3d::UnitX());
    const arm_sim::GraspCandidate c{g, 2 * arm_sim::kFingerStrokeM};
    const bool blocked = !precheck.check(c).empty();
    const bool ok = !blocked && arm_sim::run_floating_grasp_trial(scene, robot, c, trial).outcome == arm_sim::GraspOutcome::kSuccess;
    successes += ok;
    grasps.push_back({{"world_T_tcp", grasp_dataset::pose_json(g)}, {"opening_m", c.opening_m}, {"source", "test"},
                      {"by", blocked ? "precheck" : "physics"}, {"outcome", ok ? "success" : "fail"}});
  }
  ASSERT_GT(successes, 0);
  ASSERT_LT(successes, 4);
  const std::string shard = (dir / "shard_labels.zst").string();
  grasp_dataset::append_record(shard, {{"type", "header"}, {"tool", "test"}});
  grasp_dataset::append_record(shard, {{"type", "scene"}, {"seed", seed}, {"split", "test"}, {"kind", "single"},
                                       {"pose_hash", std::to_string(scene.pose_hash())}, {"grasps", grasps}});
  auto run = [&](const std::string& name, const std::string& args) {
    const std::string out = (dir / name).string();
    const int rc = run_command(std::string(AGDDS_BIN_LABEL_RESOLUTION) + " --shards " + shard + " --copies 2 " + args +
                               " --out-dir " + out + " > " + out + ".log 2>&1");
    EXPECT_EQ(rc, 0) << std::ifstream(out + ".log").rdbuf();
    json j;
    std::ifstream(out + "/resolution.json") >> j;
    return j;
  };
  const json exact = run("exact", "--translation-mm 0 --rotation-deg 0 --threads 1");
  EXPECT_EQ(exact["all"]["labels"], 4);
  EXPECT_EQ(exact["all"]["successes"], successes);
  EXPECT_EQ(exact["all"]["replay_agree"], 4);
  EXPECT_EQ(exact["all"]["copies"], 8);
  EXPECT_EQ(exact["all"]["flips"], 0);
  EXPECT_DOUBLE_EQ(exact["all"]["local_rate_ap"].get<double>(), 1.0);

  // Copies 3 cm / 20 degrees off: the successful grasp's copies miss, so outcomes flip.
  json one = run("one", "--translation-mm 30 --rotation-deg 20 --threads 1");
  json two = run("two", "--translation-mm 30 --rotation-deg 20 --threads 2");
  EXPECT_EQ(one["all"]["replay_agree"], 4);
  EXPECT_GT(one["all"]["flips"].get<int>(), 0);
  for (json* j : {&one, &two}) {
    j->erase("seconds");
    for (json& s : (*j)["scenes"]) s.erase("seconds");
  }
  EXPECT_EQ(one, two);
  std::stringstream md;
  md << std::ifstream(dir / "one" / "resolution.md").rdbuf();
  EXPECT_NE(md.str().find("| all | 4 |"), std::string::npos) << md.str();
}

}  // namespace
}  // namespace agdds::grasp_eval
