// The grasp model's training (tools/grasp_training): the finite-difference form of score matching
// against the exact loss's parameter gradient, the quantised AP against a direct computation and
// its gradient against central differences, the loss falling on a separable set, checkpoint resume
// and thread counts bitwise, and the tool writing a weights file with its hash and command line.
// Data: synthetic shards of a box target whose successes are top-down grasps.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <Eigen/Geometry>
#include <unistd.h>

#include "agdds/grasp/gripper.hpp"
#include "agdds/grasp/se3_noise.hpp"
#include "agdds/inference/grasp_inference.hpp"
#include "agdds/inference/grasp_model_file.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "average_precision.hpp"
#include "grasp_dataset_io.hpp"
#include "grasp_training.hpp"
#include "grasp_training_data.hpp"
#include "probability_calibration.hpp"

namespace agdds::grasp_training {
namespace {

using nlohmann::json;

json pose_json(const Pose& p) {
  const Eigen::Quaterniond q(p.linear());
  const Eigen::Vector3d t = p.translation();
  return json::array({t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()});
}

const char* split_of(std::uint64_t seed) { return seed % 10 == 9 ? "test" : seed % 10 == 8 ? "validation" : "train"; }

// A 6 x 4 x 10 cm box on the table at (0.5, 0, 0): its faces as target Gaussians, a table patch as
// background; each map (after v views) drops a random fifth of the points and jitters the rest.
json box_scene_record(std::uint64_t seed, int successes, int failures) {
  std::mt19937_64 rng(grasp::sample_stream_seed(seed, 99));
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform;
  const Eigen::Vector3d origin(0.5, 0.0, 0.05);
  json maps = json::array();
  for (int views = 2; views <= 5; ++views) {
    grasp_dataset::MapPoints mp;
    mp.origin_world = origin;
    std::vector<Eigen::Vector3f> offsets;
    auto add = [&](Eigen::Vector3d p_world, float target) {
      if (uniform(rng) < 0.2) return;
      p_world += 0.001 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
      offsets.push_back((p_world - origin).cast<float>());
      mp.target_prob.push_back(target);
      mp.opacity.push_back(0.9f);
    };
    const double hx = 0.03, hy = 0.02, h = 0.10;
    for (double a = -hx; a <= hx + 1e-9; a += 0.006)
      for (double b = -hy; b <= hy + 1e-9; b += 0.006) add({0.5 + a, b, h}, 0.95f);  // top
    for (double z = 0.0; z <= h + 1e-9; z += 0.008) {
      for (double a = -hx; a <= hx + 1e-9; a += 0.008) add({0.5 + a, -hy, z}, 0.95f), add({0.5 + a, hy, z}, 0.95f);
      for (double b = -hy; b <= hy + 1e-9; b += 0.008) add({0.5 - hx, b, z}, 0.95f), add({0.5 + hx, b, z}, 0.95f);
    }
    for (double x = -0.1; x <= 0.1 + 1e-9; x += 0.012)
      for (double y = -0.1; y <= 0.1 + 1e-9; y += 0.012)
        if (std::abs(x) > hx + 0.005 || std::abs(y) > hy + 0.005) add({0.5 + x, y, 0.0}, 0.02f);
    mp.offsets_m.resize(3, static_cast<int>(offsets.size()));
    for (std::size_t i = 0; i < offsets.size(); ++i) mp.offsets_m.col(static_cast<int>(i)) = offsets[i];
    maps.push_back({{"views", views}, {"points", grasp_dataset::encode_map_points(mp)}});
  }
  json grasps = json::array();
  for (int i = 0; i < successes; ++i) {  // top-down, closing across the 4 cm side, 2.5 cm deep
    const double yaw = 0.15 * normal(rng);
    const Eigen::Vector3d hint(-std::sin(yaw), std::cos(yaw), 0.0);
    const Eigen::Vector3d position(0.5 + 0.01 * normal(rng), 0.003 * normal(rng), 0.075 + 0.003 * normal(rng));
    grasps.push_back({{"world_T_tcp", pose_json(grasp::make_tcp_frame(position, {0, 0, -1}, hint))},
                      {"outcome", "success"}, {"by", "physics"}, {"source", "antipodal"}, {"opening_m", 0.06},
                      {"arm_executable", true}});
  }
  for (int i = 0; i < failures; ++i) {  // anywhere near the box, any orientation
    Pose g = Pose::Identity();
    g.linear() = grasp::uniform_rotation(rng);
    g.translation() = Eigen::Vector3d(0.5, 0.0, 0.06) + 0.04 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    grasps.push_back({{"world_T_tcp", pose_json(g)}, {"outcome", i % 2 ? "drop" : "fail"}, {"by", i % 3 ? "physics" : "precheck"},
                      {"source", "random"}, {"opening_m", 0.08}, {"arm_executable", false}});
  }
  return {{"type", "scene"}, {"seed", seed}, {"split", split_of(seed)}, {"kind", "single"}, {"maps", maps}, {"grasps", grasps}};
}

class GraspTraining : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::filesystem::path(std::filesystem::temp_directory_path() /
                                     ("agdds_grasp_training_" + std::to_string(static_cast<long>(::getpid()))));
    std::filesystem::remove_all(*dir_);
    std::filesystem::create_directories(*dir_);
    const std::string shard = (*dir_ / "shard_000000_000010.zst").string();
    grasp_dataset::append_record(shard, {{"type", "header"}, {"tool", "test"}, {"format", 1}});
    for (std::uint64_t seed = 0; seed < 10; ++seed) grasp_dataset::append_record(shard, box_scene_record(seed, 10, 14));
    grasp_dataset::append_record(shard, {{"type", "scene"}, {"seed", 10}, {"error", "simulated failure"}});
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  static inference::GraspEnergyArchitecture small_architecture() {
    inference::GraspEnergyArchitecture a;
    a.hidden_units = 24;
    return a;
  }
  static TrainingSettings small_settings() {
    TrainingSettings s;
    s.epochs = 4;
    s.batch_size = 48;
    s.learning_rate = 3e-3;
    s.seed = 5;
    return s;
  }
  static std::filesystem::path* dir_;
};
std::filesystem::path* GraspTraining::dir_ = nullptr;

TEST_F(GraspTraining, LoadsScenesMapsAndSplits) {
  const inference::GraspEnergyModel model(small_architecture(), 1);
  const TrainingData data = load_training_data(list_shards(dir_->string()), {}, model);
  ASSERT_EQ(data.scenes.size(), 10u);
  EXPECT_EQ(data.skipped_error_records, 1);
  EXPECT_EQ(data.skipped_maps, 0);
  EXPECT_EQ(data.scene_count(Split::kTrain), 8);
  EXPECT_EQ(data.scene_count(Split::kValidation), 1);
  EXPECT_EQ(data.scene_count(Split::kTest), 1);
  EXPECT_EQ(data.grasp_count(Split::kTrain), 8 * 24);
  EXPECT_EQ(data.success_count(Split::kTrain), 8 * 10);
  EXPECT_EQ(data.items(Split::kTrain).size(), 8u * 4u * 24u);  // every grasp with every map
  for (const TrainingScene& s : data.scenes) {
    ASSERT_EQ(s.maps.size(), 4u);
    EXPECT_EQ(s.maps.front().view_count, 2);
    EXPECT_GT(s.maps.front().points.target.cols(), 16);
    EXPECT_GT(s.maps.front().points.background.cols(), 16);
    EXPECT_NEAR(s.maps.front().points.centre_world.x(), 0.5, 0.01);
  }
  TrainingDataSettings below;
  below.seed_ranges = parse_seed_ranges("0-2,5,7-8");
  const TrainingData fewer = load_training_data(list_shards(dir_->string()), below, model);
  EXPECT_EQ(fewer.scenes.size(), 6u);
  EXPECT_EQ(format_seed_ranges(fewer.seeds), "0-2,5,7-8");
  EXPECT_THROW(parse_seed_ranges("3-1"), std::invalid_argument);
  EXPECT_THROW(parse_seed_ranges("a"), std::invalid_argument);
  EXPECT_NE(fewer.hash, data.hash);
  EXPECT_EQ(load_training_data(list_shards(dir_->string()), {}, model).hash, data.hash);
}

TEST_F(GraspTraining, GivenSampledRecordsThenTheirGraspsJoinTheSceneOfTheSameSeedAndPoseHash) {
  const inference::GraspEnergyModel model(small_architecture(), 1);
  const std::filesystem::path extra_dir = *dir_ / "sampled";
  std::filesystem::create_directories(extra_dir);
  const std::string extra = (extra_dir / "sampled_test.zst").string();
  grasp_dataset::append_record(extra, {{"type", "header"}, {"tool", "test"}, {"format", 1}});
  const json drop = {{"world_T_tcp", pose_json(Pose::Identity())}, {"outcome", "drop"}, {"by", "physics"},
                     {"source", "sampled"}, {"opening_m", 0.08}};
  grasp_dataset::append_record(extra, {{"type", "sampled"}, {"seed", 3}, {"pose_hash", ""}, {"grasps", {drop, drop}}});
  grasp_dataset::append_record(extra, {{"type", "sampled"}, {"seed", 99}, {"pose_hash", ""}, {"grasps", {drop}}});
  grasp_dataset::append_record(extra, {{"type", "sampled"}, {"seed", 4}, {"pose_hash", "other"}, {"grasps", {drop}}});
  const TrainingData plain = load_training_data(list_shards(dir_->string()), {}, model);
  std::vector<std::string> files = list_shards(dir_->string());
  for (const std::string& f : list_shards(extra_dir.string())) files.push_back(f);
  const TrainingData with = load_training_data(files, {}, model);
  EXPECT_EQ(with.sampled_grasps, 2);
  EXPECT_EQ(with.skipped_sampled_records, 2) << "no scene of seed 99; seed 4 has another pose hash";
  ASSERT_EQ(with.scenes.size(), plain.scenes.size());
  EXPECT_EQ(with.scenes[3].world_T_tcp.size(), plain.scenes[3].world_T_tcp.size() + 2);
  EXPECT_EQ(with.scenes[3].success.back(), 0);
  EXPECT_EQ(with.scenes[4].world_T_tcp.size(), plain.scenes[4].world_T_tcp.size());
  EXPECT_NE(with.hash, plain.hash) << "the training-set hash covers the merged grasps";
  std::filesystem::remove_all(extra_dir);
}

// Empty-grasp negatives: failures known without physics, near the scene's labels, with no target
// point of any map in the fingers' sweep grown by the margin; the same poses on every load, and
// another training-set hash.
TEST_F(GraspTraining, EmptyGraspNegativesHoldNoTargetPointAndAreDeterministic) {
  const inference::GraspEnergyModel model(small_architecture(), 1);
  const TrainingData plain = load_training_data(list_shards(dir_->string()), {}, model);
  EXPECT_EQ(plain.empty_grasp_negatives, 0);
  EXPECT_GT(plain.empty_labels, 0) << "the random failures near the box include empty grasps";
  EXPECT_EQ(plain.empty_label_successes, 0) << "every top-down success closes on the box";
  TrainingDataSettings with_settings;
  with_settings.empty_grasp_negatives = 6;
  with_settings.empty_grasp_margin_m = 0.01;
  const TrainingData with = load_training_data(list_shards(dir_->string()), with_settings, model);
  EXPECT_NE(with.hash, plain.hash);
  EXPECT_GE(with.empty_grasp_negatives, 10 * 5) << "most draws find a pose that misses the box";
  EXPECT_LE(with.empty_grasp_negatives, 10 * 6);
  int added = 0;
  for (std::size_t s = 0; s < with.scenes.size(); ++s) {
    const TrainingScene& a = plain.scenes[s];
    const TrainingScene& b = with.scenes[s];
    ASSERT_GE(b.world_T_tcp.size(), a.world_T_tcp.size());
    for (std::size_t g = a.world_T_tcp.size(); g < b.world_T_tcp.size(); ++g, ++added) {
      EXPECT_EQ(b.success[g], 0);
      for (const TrainingMap& m : b.maps) {
        const Eigen::Matrix3Xd target_world = m.points.target.colwise() + m.points.centre_world;
        EXPECT_FALSE(inference::finger_sweep_holds_any(target_world, b.world_T_tcp[g], 0.0099));
      }
      double nearest = 1e9;  // 2-8 cm from one of the scene's labels
      for (std::size_t l = 0; l < a.world_T_tcp.size(); ++l)
        nearest = std::min(nearest, (a.world_T_tcp[l].translation() - b.world_T_tcp[g].translation()).norm());
      EXPECT_LE(nearest, 0.08 + 1e-9);
    }
  }
  EXPECT_EQ(added, with.empty_grasp_negatives);
  const TrainingData again = load_training_data(list_shards(dir_->string()), with_settings, model);
  EXPECT_EQ(again.hash, with.hash);
  for (std::size_t s = 0; s < with.scenes.size(); ++s) {
    ASSERT_EQ(again.scenes[s].world_T_tcp.size(), with.scenes[s].world_T_tcp.size());
    for (std::size_t g = 0; g < with.scenes[s].world_T_tcp.size(); ++g)
      EXPECT_TRUE(again.scenes[s].world_T_tcp[g].isApprox(with.scenes[s].world_T_tcp[g], 0.0));
  }
}

// Seeds from kFirstHeldOutSeed are the benchmark's and the evaluations' unseen piles: a shard that
// holds one is refused outright, not filtered, so it cannot slip in through a seed range.
TEST_F(GraspTraining, AShardWithAHeldOutSeedIsRefused) {
  const inference::GraspEnergyModel model(small_architecture(), 1);
  const std::filesystem::path held_dir = *dir_ / "held_out";
  std::filesystem::create_directories(held_dir);
  const std::string shard = (held_dir / "held_out.zst").string();
  grasp_dataset::append_record(shard, {{"type", "header"}, {"tool", "test"}, {"format", 1}});
  grasp_dataset::append_record(shard, box_scene_record(grasp_dataset::kFirstHeldOutSeed + 3, 2, 2));
  std::vector<std::string> files = list_shards(dir_->string());
  files.push_back(shard);
  try {
    load_training_data(files, {}, model);
    ADD_FAILURE() << "a held-out seed was loaded for training";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("seed 1000003 is in the held-out range"), std::string::npos) << e.what();
  }
  TrainingDataSettings only_low;
  only_low.seed_ranges = parse_seed_ranges("0-9");
  EXPECT_THROW(load_training_data(files, only_low, model), std::runtime_error);
  std::filesystem::remove_all(held_dir);
}

TEST_F(GraspTraining, NoiseScheduleIsTheReferences) {
  EXPECT_NEAR(noise_sigma(1.0), std::sqrt(0.75 / (2.0 * std::log(2.0))), 1e-15);
  EXPECT_NEAR(noise_sigma(1e-5), std::sqrt(1e-5), 1e-7);
}

// The finite-difference form against the exact loss: central differences of
// L(theta) = mean_j |grad_j E(g~; theta) - z_j / sigma|, computed with the exact pose gradient.
TEST_F(GraspTraining, FiniteDifferenceScoreMatchingMatchesExactGradient) {
  inference::GraspEnergyModel model(small_architecture(), 3);
  model.mutable_parameters()(model.log_temperature_index()) = 0.3;  // T != 0
  const TrainingData data = load_training_data(list_shards(dir_->string()), {}, model);
  inference::GraspEnergyWorkspace ws(model.architecture());
  std::mt19937_64 rng(17);
  int checked = 0;
  for (int case_index = 0; case_index < 4; ++case_index) {
    const TrainingScene& scene = data.scenes[case_index];
    const int grasp = case_index % 2 == 0 ? 0 : 15;  // a success, then a failure
    const bool success = scene.success[grasp] != 0;
    ASSERT_EQ(success, case_index % 2 == 0);
    Pose g = scene.world_T_tcp[grasp];
    g.translation() -= scene.maps[1].points.centre_world;
    const inference::ScenePointIndex& index = *scene.maps[1].index;
    const ScoreMatchingNoise noise = draw_score_matching_noise(0.05, 0.3, rng);
    Eigen::VectorXd fd = Eigen::VectorXd::Zero(model.parameter_count());
    const double loss = score_matching_loss_and_gradient(model, index, g, success, noise, 1e-4, 1.0, ws, &fd);
    EXPECT_DOUBLE_EQ(loss, score_matching_loss(model, index, g, success, noise, ws));
    // Parameters: a spread over W1, all of b1, a spread of W2, all of W3, b3 and T.
    std::vector<int> which;
    for (int i = 0; i < model.parameter_count(); i += 97) which.push_back(i);
    for (int i = model.parameter_count() - 80; i < model.parameter_count(); ++i) which.push_back(i);
    double max_abs = 0.0, max_err = 0.0;
    for (int i : which) {
      const double h = 1e-6, saved = model.parameters()(i);
      model.mutable_parameters()(i) = saved + h;
      const double lp = score_matching_loss(model, index, g, success, noise, ws);
      model.mutable_parameters()(i) = saved - h;
      const double lm = score_matching_loss(model, index, g, success, noise, ws);
      model.mutable_parameters()(i) = saved;
      const double exact = (lp - lm) / (2 * h);
      max_abs = std::max(max_abs, std::abs(exact));
      max_err = std::max(max_err, std::abs(exact - fd(i)));
      ++checked;
    }
    std::printf("case %d (%s): max |dL/dtheta| %.4g, max |finite-difference form - exact| %.3g\n", case_index,
                success ? "success" : "failure", max_abs, max_err);
    EXPECT_GT(max_abs, 1e-3) << "case " << case_index;
    EXPECT_LT(max_err, 3e-4 * max_abs + 1e-7) << "case " << case_index << " max |grad| " << max_abs;
    EXPECT_NE(fd(model.log_temperature_index()), 0.0);
  }
  EXPECT_GT(checked, 500);
}

// Direct computation of the quantised AP from its definition (soft counts of every bin from
// scratch, precision and recall per bin).
double direct_quantized_ap(const std::vector<double>& x, const std::vector<std::uint8_t>& pos, int bins) {
  const double width = 1.0 / (bins - 1);
  double n_pos = 0;
  for (auto p : pos) n_pos += p;
  double ap = 0.0;
  for (int m = bins - 1; m >= 0; --m) {
    double np_m = 0, cum = 0, cum_pos = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      for (int m2 = m; m2 < bins; ++m2) {
        const double w = std::max(0.0, 1.0 - std::abs(x[i] - m2 * width) / width);
        cum += w;
        if (pos[i]) cum_pos += w;
        if (m2 == m && pos[i]) np_m += w;
      }
    }
    if (cum > 0) ap += (cum_pos / cum) * (np_m / n_pos);
  }
  return ap;
}

TEST_F(GraspTraining, QuantizedAveragePrecisionMatchesDirectAndItsGradient) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<double> x(40);
    std::vector<std::uint8_t> pos(40);
    for (int i = 0; i < 40; ++i) {
      pos[i] = u(rng) < 0.4;
      x[i] = std::clamp(u(rng) * 0.6 + (pos[i] ? 0.35 : 0.0), 0.001, 0.999);
    }
    std::vector<double> grad;
    const double ap = quantized_average_precision(x, pos, 25, &grad);
    EXPECT_NEAR(ap, direct_quantized_ap(x, pos, 25), 1e-12);
    for (int i = 0; i < 40; ++i) {
      const double h = 1e-7;
      std::vector<double> xp = x, xm = x;
      xp[i] += h;
      xm[i] -= h;
      const double numeric = (quantized_average_precision(xp, pos, 25, nullptr) - quantized_average_precision(xm, pos, 25, nullptr)) / (2 * h);
      EXPECT_NEAR(grad[i], numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << "trial " << trial << " score " << i;
    }
  }
  // Scores on distinct bin centres: the quantised AP is the exact AP.
  const std::vector<double> centres = {1.0, 22.0 / 24, 20.0 / 24, 12.0 / 24, 3.0 / 24, 0.0};
  const std::vector<std::uint8_t> labels = {1, 0, 1, 1, 0, 1};
  EXPECT_NEAR(quantized_average_precision(centres, labels, 25, nullptr), average_precision(centres, labels), 1e-12);
  EXPECT_NEAR(average_precision(centres, labels), (1.0 + 2.0 / 3 + 3.0 / 4 + 4.0 / 6) / 4, 1e-12);
  // ECE: two bins, one calibrated, one off by 0.3.
  EXPECT_NEAR(expected_calibration_error({0.5, 0.5, 0.9, 0.9}, {1, 0, 1, 1}, 15), 0.5 * 0.0 + 0.5 * 0.1, 1e-12);
}

TEST_F(GraspTraining, LossFallsOnSeparableSet) {
  const inference::GraspEnergyModel model(small_architecture(), 5);
  const TrainingData data = load_training_data(list_shards(dir_->string()), {}, model);
  TrainingSettings s = small_settings();
  s.epochs = 6;
  GraspTrainer trainer(s, data, model);
  splat::ThreadPool pool(2);
  const ValidationFigures before = validate_model(trainer.model(), data, data.items(Split::kValidation), noise_sigma(1e-3), pool);
  while (!trainer.finished()) trainer.run_epoch(pool);
  const auto& h = trainer.history();
  EXPECT_LT(h.back().average_precision_loss, 0.5 * h.front().average_precision_loss);
  EXPECT_GT(h.back().validation_ap_success, 0.95);
  EXPECT_GT(h.back().validation_ap_success, before.ap_success);
}

// Score matching alone: its loss on fixed (item, noise) draws falls (common random numbers: the
// per-epoch means are dominated by the draws of the lowest noise levels).
double fixed_draw_score_loss(const inference::GraspEnergyModel& model, const TrainingData& data) {
  inference::GraspEnergyWorkspace ws(model.architecture());
  std::mt19937_64 rng(11);
  double sum = 0.0;
  const std::vector<TrainingItem> items = data.items(Split::kTrain);
  for (std::size_t i = 0; i < items.size(); i += 3) {
    const TrainingScene& scene = data.scenes[items[i].scene];
    Pose g = scene.world_T_tcp[items[i].grasp];
    g.translation() -= scene.maps[items[i].map].points.centre_world;
    const ScoreMatchingNoise noise = draw_score_matching_noise(1e-5, 1.0, rng);
    sum += score_matching_loss(model, *scene.maps[items[i].map].index, g, scene.success[items[i].grasp] != 0, noise, ws);
  }
  return sum;
}

TEST_F(GraspTraining, ScoreMatchingLossFallsAlone) {
  const inference::GraspEnergyModel model(small_architecture(), 5);
  const TrainingData data = load_training_data(list_shards(dir_->string()), {}, model);
  TrainingSettings s = small_settings();
  s.epochs = 6;
  s.score_matching_weight = 1.0;
  s.average_precision_weight = 0.0;
  GraspTrainer trainer(s, data, model);
  splat::ThreadPool pool(2);
  const double before = fixed_draw_score_loss(trainer.model(), data);
  while (!trainer.finished()) trainer.run_epoch(pool);
  const double after = fixed_draw_score_loss(trainer.model(), data);
  std::printf("score-matching loss on fixed draws: %.4f before, %.4f after 6 epochs\n", before, after);
  EXPECT_LT(after, before);
}

TEST_F(GraspTraining, ResumedRunEqualsUninterruptedAndThreadCountsAgree) {
  const inference::GraspEnergyModel model(small_architecture(), 7);
  const TrainingData data = load_training_data(list_shards(dir_->string()), {}, model);
  TrainingSettings s = small_settings();
  s.epochs = 3;
  splat::ThreadPool one(1), three(3);
  GraspTrainer straight(s, data, model);
  while (!straight.finished()) straight.run_epoch(three);

  const std::string checkpoint = (*dir_ / "resume.ckpt").string();
  {
    GraspTrainer first(s, data, model);
    first.run_epoch(one);
    first.save_checkpoint(checkpoint);
  }
  GraspTrainer resumed(s, data, inference::GraspEnergyModel(small_architecture(), 123));  // other start: overwritten
  resumed.load_checkpoint(checkpoint);
  EXPECT_EQ(resumed.epochs_done(), 1);
  while (!resumed.finished()) resumed.run_epoch(one);
  ASSERT_EQ(resumed.model().parameters().size(), straight.model().parameters().size());
  EXPECT_TRUE((resumed.model().parameters().array() == straight.model().parameters().array()).all())
      << "max diff " << (resumed.model().parameters() - straight.model().parameters()).cwiseAbs().maxCoeff();
  EXPECT_EQ(resumed.history().size(), 3u);
  EXPECT_EQ(resumed.history().back().loss, straight.history().back().loss);

  TrainingSettings other = s;
  other.seed = 6;
  GraspTrainer wrong_seed(other, data, model);
  EXPECT_THROW(wrong_seed.load_checkpoint(checkpoint), std::runtime_error);
  TrainingSettings other_rate = s;
  other_rate.learning_rate *= 2;
  GraspTrainer wrong_rate(other_rate, data, model);
  EXPECT_THROW(wrong_rate.load_checkpoint(checkpoint), std::runtime_error);
  TrainingSettings longer = s;
  longer.epochs = 5;  // more epochs continue the same run
  GraspTrainer extended(longer, data, model);
  EXPECT_NO_THROW(extended.load_checkpoint(checkpoint));
}

TEST_F(GraspTraining, ToolWritesWeightsFileWithHashAndCommandLine) {
  const std::string out = (*dir_ / "model.bin").string(), curves = (*dir_ / "curves.png").string();
  const std::string checkpoint = (*dir_ / "tool.ckpt").string();
  const std::string base = std::string(AGDDS_BIN_TRAIN_GRASP_MODEL) + " --data " + dir_->string() + " --out " + out +
                           " --hidden-units 24 --batch 48 --threads 2 --checkpoint " + checkpoint + " --curves " + curves;
  ASSERT_EQ(std::system((base + " --epochs 1 > /dev/null").c_str()), 0);
  ASSERT_EQ(std::system((base + " --epochs 2 > " + (*dir_ / "log.txt").string()).c_str()), 0);  // resumes after epoch 1
  EXPECT_TRUE(std::filesystem::exists(curves));
  EXPECT_GT(std::filesystem::file_size(curves), 1000u);
  inference::GraspEnergyArchitecture a = small_architecture();
  const inference::GraspModelFile file = inference::load_grasp_model(out, a);
  const inference::GraspEnergyModel probe(a, 1);
  EXPECT_EQ(file.training_set_hash, load_training_data(list_shards(dir_->string()), {}, probe).hash);
  EXPECT_NE(file.command_line.find("agdds_train_grasp_model --data"), std::string::npos);
  EXPECT_NE(file.command_line.find("--epochs 2"), std::string::npos);
  EXPECT_EQ(std::system((std::string(AGDDS_BIN_TRAIN_GRASP_MODEL) + " --data " + dir_->string() + "/none --out " + out +
                         " 2> /dev/null").c_str()) != 0, true);
}

// Outcomes drawn from sigmoid(scale * logit(p) + bias) with a seeded generator: p and whether each succeeded.
void draw_calibration_samples(double scale, double bias, int n, std::vector<double>& p, std::vector<bool>& ok) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> logit(0.0, 2.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < n; ++i) {
    const double u = logit(rng);
    p.push_back(1.0 / (1.0 + std::exp(-u)));
    ok.push_back(uniform(rng) < 1.0 / (1.0 + std::exp(-(scale * u + bias))));
  }
}

TEST(ProbabilityCalibration, GivenOutcomesOfAKnownMapThenTheFitRecoversIt) {
  std::vector<double> p;
  std::vector<bool> ok;
  draw_calibration_samples(0.5, -1.0, 4000, p, ok);
  const CalibrationFit fit = fit_probability_calibration(p, ok);
  EXPECT_NEAR(fit.calibration.scale, 0.5, 0.05);
  EXPECT_NEAR(fit.calibration.bias, -1.0, 0.1);
  EXPECT_LT(fit.log_loss_after, fit.log_loss_before);
  // Already calibrated outcomes: the fit stays near the identity.
  std::vector<double> p2;
  std::vector<bool> ok2;
  draw_calibration_samples(1.0, 0.0, 4000, p2, ok2);
  const CalibrationFit same = fit_probability_calibration(p2, ok2);
  EXPECT_NEAR(same.calibration.scale, 1.0, 0.1);
  EXPECT_NEAR(same.calibration.bias, 0.0, 0.1);
}

TEST(ProbabilityCalibration, GivenNoFiniteOrOrderKeepingFitThenItIsRefused) {
  EXPECT_THROW(fit_probability_calibration({0.2, 0.9}, {true, true}), std::invalid_argument);
  EXPECT_THROW(fit_probability_calibration({0.2}, {true}), std::invalid_argument);
  EXPECT_THROW(fit_probability_calibration({0.2, 1.5}, {true, false}), std::invalid_argument);
  EXPECT_THROW(fit_probability_calibration({0.2, 0.3}, {true}), std::invalid_argument);
  // High p_S fails, low p_S succeeds: only a negative scale fits.
  std::vector<double> p;
  std::vector<bool> ok;
  for (int i = 0; i < 100; ++i) {
    p.push_back(0.05 + 0.009 * i);
    ok.push_back(i < 40 || i % 7 == 0);
  }
  EXPECT_THROW(fit_probability_calibration(p, ok), std::runtime_error);
}

TEST_F(GraspTraining, CalibrationToolFitsTheModelsOwnValidationSamplesOnly) {
  const std::filesystem::path dir = *dir_ / "calibration";
  std::filesystem::create_directories(dir);
  const std::string model = (dir / "model.agm").string(), out = (dir / "calibrated.agm").string();
  inference::GraspEnergyArchitecture a;
  a.hidden_units = 8;
  inference::save_grasp_model(model, inference::GraspEnergyModel(a, 3), "hash-A", "agdds_train_grasp_model --test");
  const std::string sampled = (dir / "sampled.zst").string();
  grasp_dataset::append_record(sampled, {{"type", "header"}, {"tool", "test"}});
  auto record = [](const std::string& hash, const char* split, double scale, double bias) {
    std::vector<double> p;
    std::vector<bool> ok;
    draw_calibration_samples(scale, bias, 1500, p, ok);
    json grasps = json::array();
    for (std::size_t i = 0; i < p.size(); ++i) grasps.push_back({{"p_success", p[i]}, {"outcome", ok[i] ? "success" : "drop"}});
    return json{{"type", "sampled"}, {"seed", 8}, {"split", split}, {"model_training_set_hash", hash}, {"grasps", grasps}};
  };
  grasp_dataset::append_record(sampled, record("hash-A", "validation", 0.5, -1.0));
  // Another model's samples and training-split samples would pull the fit elsewhere.
  grasp_dataset::append_record(sampled, record("hash-B", "validation", 3.0, 2.0));
  grasp_dataset::append_record(sampled, record("hash-A", "train", 3.0, 2.0));
  const std::string log = (dir / "log.txt").string();
  const std::string command = std::string(AGDDS_BIN_CALIBRATE_GRASP_MODEL) + " --model " + model + " --sampled " + sampled +
                              " --out " + out + " > " + log + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << std::ifstream(log).rdbuf();
  const inference::GraspModelFile f = inference::load_grasp_model(out);
  EXPECT_NEAR(f.model.calibration().scale, 0.5, 0.1);
  EXPECT_NEAR(f.model.calibration().bias, -1.0, 0.2);
  EXPECT_EQ(f.training_set_hash, "hash-A");
  EXPECT_NE(f.command_line.find("agdds_train_grasp_model --test && agdds_calibrate_grasp_model"), std::string::npos)
      << f.command_line;
  EXPECT_EQ(f.model.parameters(), inference::load_grasp_model(model).model.parameters());
  // A calibrated file is refused as input: its p_S are no longer the raw ones.
  const std::string again = std::string(AGDDS_BIN_CALIBRATE_GRASP_MODEL) + " --model " + out + " --sampled " + sampled +
                            " --out " + (dir / "twice.agm").string() + " > " + log + " 2>&1";
  EXPECT_NE(std::system(again.c_str()), 0);
}

}  // namespace
}  // namespace agdds::grasp_training
