// MapTrainer: a ground-truth map of 36 Gaussians is rendered into two training views and one
// held-out view (48 x 48); training a grey RGB-D initialisation on the two training views lowers
// the loss and raises the held-out PSNR, with refinement running; a run is bitwise reproducible
// for a seed; refinement prunes a transparent Gaussian and keeps the survivors' Adam moments.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <utility>
#include <stdexcept>
#include <vector>

#include "agdds/mapping/map_trainer.hpp"
#include "agdds/mapping/rgbd_initialization.hpp"
#include "agdds/splat/splat_renderer.hpp"
#include "synthetic_scene.hpp"

namespace agdds::mapping {
namespace {

struct Scene {
  std::vector<TrainingFrame> train;
  TrainingFrame held_out;
};

Scene make_scene() {
  const splat::GaussianMap gt = ground_truth();
  return {{view_of(gt, -0.12, 0.0), view_of(gt, 0.12, 0.05)}, view_of(gt, 0.0, -0.06)};
}

// RGB-D initialisation from the training views on a 5 cm grid, then made grey and undecided.
splat::GaussianMap grey_initialisation(const Scene& scene) {
  RgbdInitSettings s;
  s.voxel_size_m = 0.05;
  splat::GaussianMap m = initialize_from_rgbd(scene.train, s);
  m.colors.setZero();
  m.target_logits.setZero();
  return m;
}

MapTrainerSettings test_settings() {
  MapTrainerSettings s;
  s.adam.scene_extent_m = 0.5;
  s.adam.means_decay_steps = 300;
  s.adam.colors_lr = 1e-2;  // faster than the reference 2.5e-3 so 300 steps fit the colours
  s.refine_every = 100;
  s.densify_grad_threshold = 0.0;  // every visible Gaussian qualifies; the top fraction bounds it
  s.densify_top_fraction = 0.05;
  s.seed = 7;
  return s;
}

TEST(MapTrainer, TrainingRaisesHeldOutPsnrAndLowersTheLoss) {
  const Scene scene = make_scene();
  const splat::GaussianMap init = grey_initialisation(scene);
  ASSERT_GT(init.size(), 20);
  const double psnr_before = held_out_psnr(init, scene.held_out);
  MapTrainer trainer(init, test_settings());
  for (const TrainingFrame& f : scene.train) trainer.add_frame(f);
  std::vector<double> losses;
  int calls = 0;
  int last_count = 0;
  trainer.train(300, [&](int step, double loss, int n) {
    EXPECT_EQ(step, calls);
    ++calls;
    losses.push_back(loss);
    last_count = n;
  });
  ASSERT_EQ(calls, 300);
  EXPECT_EQ(trainer.step_count(), 300);
  EXPECT_EQ(last_count, trainer.map().size());
  EXPECT_EQ(trainer.optimizer().size(), trainer.map().size());
  EXPECT_TRUE(trainer.map().validate().empty());
  // Three refinements ran and duplicated Gaussians.
  EXPECT_GT(trainer.refine_totals().duplicated, 0);
  EXPECT_EQ(trainer.map().size(), init.size() - trainer.refine_totals().pruned + trainer.refine_totals().duplicated);
  // Loss: mean of the first two steps (one per view) against the mean of the last two.
  const double first = 0.5 * (losses[0] + losses[1]);
  const double last = 0.5 * (losses[298] + losses[299]);
  EXPECT_LT(last, 0.6 * first) << "first " << first << " last " << last;
  const double psnr_after = held_out_psnr(trainer.map(), scene.held_out);
  EXPECT_GT(psnr_after, psnr_before + 10.0) << "before " << psnr_before << " dB, after " << psnr_after << " dB";
  std::printf("[ info ] held-out PSNR %.2f -> %.2f dB, loss %.4f -> %.4f, %d -> %d Gaussians (pruned %d, duplicated %d)\n",
              psnr_before, psnr_after, first, last, init.size(), trainer.map().size(), trainer.refine_totals().pruned,
              trainer.refine_totals().duplicated);
}

TEST(MapTrainer, SameFramesAndSeedGiveBitwiseTheSameMap) {
  const Scene scene = make_scene();
  const splat::GaussianMap init = grey_initialisation(scene);
  MapTrainerSettings s = test_settings();
  s.refine_every = 40;
  auto run = [&](std::uint64_t seed) {
    MapTrainerSettings ss = s;
    ss.seed = seed;
    MapTrainer t(init, ss);
    t.add_frame(scene.train[0]);
    t.add_frame(scene.train[1]);
    t.add_frame(scene.held_out);  // three frames so the seeded order matters
    std::vector<double> losses;
    t.train(100, [&](int, double loss, int) { losses.push_back(loss); });
    return std::make_pair(t.map(), losses);
  };
  const auto a = run(3), b = run(3), c = run(4);
  EXPECT_TRUE(bitwise_equal(a.first, b.first));
  EXPECT_EQ(a.second, b.second);
  EXPECT_GT(a.first.size(), init.size());  // duplication ran
  // Another seed visits the frames in another order (the first epoch's losses differ).
  EXPECT_NE(a.second, c.second);
}

TEST(MapTrainer, RefinementPrunesATransparentGaussianAndKeepsTheSurvivorsMoments) {
  const Scene scene = make_scene();
  splat::GaussianMap map = ground_truth();
  // Row 10 made transparent (opacity ~ 3.4e-4 < 0.005).
  map.opacity_logits[10] = -8.0f;
  MapTrainerSettings s = test_settings();
  s.refine_every = 1000;           // refine by hand below
  s.densify_top_fraction = 0.0;    // pruning only
  MapTrainer trainer(map, s);
  for (const TrainingFrame& f : scene.train) trainer.add_frame(f);
  trainer.train(5);
  const splat::GaussianMap before = trainer.map();
  const auto m_before = trainer.optimizer().means_moments();
  ASSERT_LT(1.0 / (1.0 + std::exp(-before.opacity_logits[10])), 0.005);
  const RefineStats st = trainer.refine();
  EXPECT_EQ(st.pruned, 1);
  EXPECT_EQ(st.duplicated, 0);
  const splat::GaussianMap& after = trainer.map();
  ASSERT_EQ(after.size(), 35);
  ASSERT_EQ(trainer.optimizer().size(), 35);
  const auto& m_after = trainer.optimizer().means_moments();
  for (int r = 0; r < 35; ++r) {
    const int src = r < 10 ? r : r + 1;
    EXPECT_EQ(after.means.row(r), before.means.row(src)) << r;
    EXPECT_EQ(after.opacity_logits[r], before.opacity_logits[src]) << r;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m_after.m[3 * r + k], m_before.m[3 * src + k]) << r;
      EXPECT_EQ(m_after.v[3 * r + k], m_before.v[3 * src + k]) << r;
    }
  }
  // Training goes on with the smaller map.
  trainer.train(3);
  EXPECT_EQ(trainer.optimizer().step_count(), 8);

  // The same through train(): the refinement after step 5 prunes it.
  s.refine_every = 5;
  MapTrainer scheduled(map, s);
  for (const TrainingFrame& f : scene.train) scheduled.add_frame(f);
  std::vector<int> counts;
  scheduled.train(6, [&](int, double, int n) { counts.push_back(n); });
  EXPECT_EQ(counts, (std::vector<int>{36, 36, 36, 36, 35, 35}));
  EXPECT_EQ(scheduled.refine_totals().pruned, 1);
  for (int r = 0; r < scheduled.map().size(); ++r) EXPECT_GT(scheduled.map().opacity_logits[r], -7.0f) << r;
}

// Refinement by hand on the 36-Gaussian ground truth (black) after 4 steps on one view: 3 chosen
// for duplication (floor(0.1 x 36)), moved by half a sigma.
MapTrainerSettings three_chosen_settings() {
  MapTrainerSettings s = test_settings();
  s.refine_every = 1000;
  s.densify_top_fraction = 0.1;
  s.clone_offset_sigmas = 0.5;
  return s;
}
std::unique_ptr<MapTrainer> trainer_after_four_steps(const MapTrainerSettings& s) {
  splat::GaussianMap map = ground_truth();
  map.colors.setZero();
  auto trainer = std::make_unique<MapTrainer>(map, s);
  trainer->add_frame(make_scene().train[0]);
  trainer->train(4);
  return trainer;
}

TEST(MapTrainer, DuplicationAppendsOffsetClonesWithZeroMoments) {
  auto owned = trainer_after_four_steps(three_chosen_settings());
  MapTrainer& trainer = *owned;
  const splat::GaussianMap before = trainer.map();
  const RefineStats st = trainer.refine();
  EXPECT_EQ(st.pruned, 0);
  ASSERT_EQ(st.duplicated, 3);
  const splat::GaussianMap& after = trainer.map();
  ASSERT_EQ(after.size(), 39);
  const auto& mm = trainer.optimizer().means_moments();
  for (int r = 36; r < 39; ++r) {
    // Each clone is some original's copy moved by half a sigma.
    int src = -1;
    for (int i = 0; i < 36; ++i)
      if (after.colors.row(r) == before.colors.row(i) && after.log_scales[r] == before.log_scales[i] &&
          std::abs((after.means.row(r) - before.means.row(i)).norm() - 0.5 * std::exp(before.log_scales[i])) < 1e-5)
        src = i;
    EXPECT_GE(src, 0) << r;
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(mm.m[3 * r + k], 0.0f);
      EXPECT_EQ(mm.v[3 * r + k], 0.0f);
    }
  }
}

TEST(MapTrainer, LargeGaussiansAreSplitInTwoSmallerHalvesInsteadOfCloned) {
  MapTrainerSettings s = three_chosen_settings();
  s.split_sigma_m = 1e-6;  // every chosen one is larger: all split
  auto owned = trainer_after_four_steps(s);
  MapTrainer& trainer = *owned;
  const splat::GaussianMap before = trainer.map();
  const RefineStats st = trainer.refine();
  ASSERT_EQ(st.duplicated, 3);
  EXPECT_EQ(st.split, 3);
  EXPECT_EQ(trainer.refine_totals().split, 3);
  const splat::GaussianMap& after = trainer.map();
  ASSERT_EQ(after.size(), 39);
  const float shrink = std::log(1.6f);
  int halves = 0;
  for (int r = 36; r < 39; ++r) {
    // The new half and its original's row: sigma / 1.6 each, one sigma apart, centred on the old mean.
    for (int i = 0; i < 36; ++i) {
      if (after.colors.row(r) != before.colors.row(i) || after.means.row(i) == before.means.row(i)) continue;
      const double old_sigma = std::exp(before.log_scales[i]);
      EXPECT_NEAR(after.log_scales[r], before.log_scales[i] - shrink, 1e-6);
      EXPECT_NEAR(after.log_scales[i], before.log_scales[i] - shrink, 1e-6);
      EXPECT_NEAR((after.means.row(r) - after.means.row(i)).norm(), old_sigma, 1e-5);
      EXPECT_LT((0.5f * (after.means.row(r) + after.means.row(i)) - before.means.row(i)).norm(), 1e-6);
      ++halves;
    }
  }
  EXPECT_EQ(halves, 3);
  // The untouched ones keep their size.
  int unchanged = 0;
  for (int i = 0; i < 36; ++i) unchanged += after.log_scales[i] == before.log_scales[i];
  EXPECT_EQ(unchanged, 33);

  // Above every sigma: no split, the clones of before.
  s.split_sigma_m = 10.0;
  EXPECT_EQ(trainer_after_four_steps(s)->refine().split, 0);
  s.split_sigma_m = -1.0;
  EXPECT_THROW(MapTrainer(ground_truth(), s), std::invalid_argument);
}

// 3DGS's opacity reset: after the step whose count is opacity_reset_at modulo opacity_reset_every,
// every opacity above the reset value is lowered to it (those below keep theirs), the opacity
// moments are zero and the other groups' are kept; nothing happens at the other steps.
TEST(MapTrainer, OpacityResetLowersOpacitiesAtItsStepAndZeroesTheirMoments) {
  MapTrainerSettings s = three_chosen_settings();
  s.opacity_reset_every = 5;
  s.opacity_reset_at = 3;
  s.opacity_reset_value = 0.05;
  splat::GaussianMap map = ground_truth();
  map.colors.setZero();
  map.opacity_logits[0] = std::log(0.02f / 0.98f);  // already below the reset value
  MapTrainer trainer(map, s);
  trainer.add_frame(make_scene().train[0]);
  trainer.train(2);
  EXPECT_EQ(trainer.opacity_resets(), 0);
  const std::vector<float> v_before(trainer.optimizer().opacity_logits_moments().v);
  ASSERT_GT(*std::max_element(v_before.begin(), v_before.end()), 0.0f) << "training moved the opacities";
  const splat::GaussianMap before_third = trainer.map();
  trainer.train(1);  // the 3rd step: reset after it
  EXPECT_EQ(trainer.opacity_resets(), 1);
  const float cap = std::log(0.05f / 0.95f);
  const splat::GaussianMap& after = trainer.map();
  for (int i = 0; i < after.size(); ++i) EXPECT_LE(after.opacity_logits[i], cap + 1e-6f) << i;
  EXPECT_LT(after.opacity_logits[0], cap - 0.5f) << "an opacity below the reset value is not raised";
  for (float m : trainer.optimizer().opacity_logits_moments().m) ASSERT_EQ(m, 0.0f);
  for (float v : trainer.optimizer().opacity_logits_moments().v) ASSERT_EQ(v, 0.0f);
  const auto& mm = trainer.optimizer().means_moments().v;
  EXPECT_GT(*std::max_element(mm.begin(), mm.end()), 0.0f) << "the means keep their moments";
  EXPECT_NE(after.opacity_logits[1], before_third.opacity_logits[1]);
  trainer.train(4);  // steps 4-7: no reset
  EXPECT_EQ(trainer.opacity_resets(), 1);
  trainer.train(1);  // step 8 = 3 mod 5
  EXPECT_EQ(trainer.opacity_resets(), 2);

  s.opacity_reset_at = 5;  // must be below opacity_reset_every
  EXPECT_THROW(MapTrainer(ground_truth(), s), std::invalid_argument);
  s.opacity_reset_at = 3;
  s.opacity_reset_value = 0.001;  // not above prune_opacity: the reset would prune everything
  EXPECT_THROW(MapTrainer(ground_truth(), s), std::invalid_argument);
  // Off (the default): the same steps leave the opacities where training put them.
  MapTrainerSettings off = three_chosen_settings();
  MapTrainer plain(map, off);
  plain.add_frame(make_scene().train[0]);
  plain.train(3);
  EXPECT_EQ(plain.opacity_resets(), 0);
  int above = 0;
  for (int i = 0; i < plain.map().size(); ++i) above += plain.map().opacity_logits[i] > cap;
  EXPECT_GT(above, 0);
}

TEST(MapTrainer, InvalidUseThrows) {
  MapTrainerSettings s;
  s.refine_every = 0;
  EXPECT_THROW(MapTrainer(ground_truth(), s), std::invalid_argument);
  s = MapTrainerSettings{};
  s.prune_opacity = 1.0;
  EXPECT_THROW(MapTrainer(ground_truth(), s), std::invalid_argument);
  splat::GaussianMap bad = ground_truth();
  bad.means(0, 0) = std::nanf("");
  EXPECT_THROW(MapTrainer(bad, MapTrainerSettings{}), std::invalid_argument);
  MapTrainer t(ground_truth());
  EXPECT_THROW(t.train(1), std::logic_error);
  EXPECT_NO_THROW(t.train(0));
  TrainingFrame f = make_scene().train[0];
  f.rgb.pop_back();
  EXPECT_THROW(t.add_frame(f), std::invalid_argument);
  EXPECT_THROW(rgb_psnr({}, {}), std::invalid_argument);
  EXPECT_TRUE(std::isinf(rgb_psnr({0.5f, 0.5f, 0.5f}, {0.5f, 0.5f, 0.5f})));
}

}  // namespace
}  // namespace agdds::mapping
