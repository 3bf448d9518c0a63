// MappingSession on the synthetic ground truth: views are accepted or refused with reasons,
// training waits for min_views, each run yields the next version with H_D equal to the sum of the
// per-view Fisher diagonals, a view of unseen surface seeds Gaussians there, runs are bitwise
// reproducible and cancellable. Also downsample_frame and the trainer's ignore mask.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>

#include "agdds/mapping/mapping_session.hpp"
#include "synthetic_scene.hpp"

namespace agdds::mapping {
namespace {

// Views 0.45 m above the surface: each sees a 0.45 m square. Views a and b overlap on the left
// half; c looks at the right edge, most of which a and b never saw.
struct Views {
  TrainingFrame a, b, c, held_out;
};

Views make_views() {
  const splat::GaussianMap gt = ground_truth();
  return {view_of(gt, -0.15, 0.0, 0.45), view_of(gt, -0.10, 0.08, 0.45), view_of(gt, 0.22, 0.0, 0.45),
          view_of(gt, -0.12, 0.04, 0.45)};
}

MappingSettings fast_settings(int steps = 150) {
  MappingSettings s;
  s.steps_per_view = steps;
  s.progress_every = 25;
  s.init.voxel_size_m = 0.03;
  s.trainer.adam.colors_lr = 1e-2;
  s.trainer.refine_every = 100;
  s.trainer.seed = 3;
  return s;
}

TEST(MappingSession, RefusesBadViewsWithTheReasonAndStaysUnchanged) {
  const Views v = make_views();
  MappingSession session("ep", fast_settings());
  TrainingFrame nan_pose = v.a;
  nan_pose.world_T_camera.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(session.add_view(1, nan_pose), "invalid frame: world_T_camera is not finite");
  TrainingFrame no_depth = v.a;
  std::fill(no_depth.depth_m.begin(), no_depth.depth_m.end(), 0.0f);
  EXPECT_EQ(session.add_view(1, no_depth), "frame has no depth return");
  EXPECT_EQ(session.view_count(), 0);
  EXPECT_EQ(session.add_view(1, v.a), "");
  EXPECT_EQ(session.add_view(1, v.b), "view 1 was already received");
  const TrainingFrame half = downsample_frame(v.b, 2);
  EXPECT_EQ(session.add_view(2, half), "frame is 24x24, the episode's first view was 48x48");
  EXPECT_EQ(session.view_count(), 1);
  EXPECT_FALSE(session.ready_to_train());  // min_views = 2
  EXPECT_THROW(session.train(), std::logic_error);
}

TEST(MappingSession, VersionsFollowViewsAndHdIsTheSumOfPerViewFisher) {
  const Views v = make_views();
  const MappingSettings settings = fast_settings();
  MappingSession session("ep", settings);
  ASSERT_EQ(session.add_view(10, v.a), "");
  ASSERT_EQ(session.add_view(11, v.b), "");
  ASSERT_TRUE(session.ready_to_train());
  int calls = 0, last_step = 0;
  const auto first = session.train([&](int step, int total, double loss, int n) {
    ++calls;
    EXPECT_EQ(total, 150);
    EXPECT_GT(step, last_step);
    EXPECT_TRUE(std::isfinite(loss));
    EXPECT_GT(n, 0);
    last_step = step;
  });
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(calls, 6);
  EXPECT_EQ(last_step, 150);
  EXPECT_EQ(first->version, 1u);
  EXPECT_EQ(first->view_ids, (std::vector<std::uint32_t>{10, 11}));
  EXPECT_EQ(first->total_steps, 150);
  EXPECT_EQ(first->seeded_gaussians, 0);
  EXPECT_FALSE(session.ready_to_train());
  EXPECT_GT(held_out_psnr(first->map, v.held_out), 24.0);

  // H_D is exactly the sum of each view's Fisher at the published map.
  ASSERT_EQ(first->h_d.size(), first->map.size());
  splat::SplatRenderer renderer(splat::RenderSettings{1});
  splat::FisherDiagonal ha, hb;
  renderer.fisher_means(first->map, v.a.camera, v.a.world_T_camera, settings.fisher, ha);
  renderer.fisher_means(first->map, v.b.camera, v.b.world_T_camera, settings.fisher, hb);
  const Eigen::MatrixXd expected = ha.means + hb.means;
  EXPECT_LT((first->h_d.means - expected).cwiseAbs().maxCoeff(), 1e-6 * expected.cwiseAbs().maxCoeff());
  EXPECT_GT(first->h_d.means.maxCoeff(), 0.0);

  // The right edge is unexplained before view c; c seeds Gaussians there and version 2 renders it.
  const double psnr_c_before = held_out_psnr(first->map, v.c);
  ASSERT_EQ(session.add_view(12, v.c), "");
  ASSERT_TRUE(session.ready_to_train());
  const auto second = session.train();
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->version, 2u);
  EXPECT_EQ(second->view_ids, (std::vector<std::uint32_t>{10, 11, 12}));
  EXPECT_EQ(second->total_steps, 300);
  EXPECT_GT(second->seeded_gaussians, 5);
  EXPECT_GT(held_out_psnr(second->map, v.c), psnr_c_before + 5.0);
  EXPECT_EQ(second->h_d.size(), second->map.size());
  EXPECT_EQ(session.latest()->version, 2u);
}

TEST(MappingSession, SameViewsAndSeedGiveBitwiseTheSameMapAndCancelStops) {
  const Views v = make_views();
  auto run = [&] {
    MappingSession s("ep", fast_settings(60));
    EXPECT_EQ(s.add_view(0, v.a), "");
    EXPECT_EQ(s.add_view(1, v.b), "");
    return *s.train();
  };
  const MapVersion x = run(), y = run();
  EXPECT_TRUE(bitwise_equal(x.map, y.map));
  EXPECT_EQ(x.h_d.means, y.h_d.means);
  EXPECT_EQ(x.final_loss, y.final_loss);

  MappingSession s("ep", fast_settings(60));
  ASSERT_EQ(s.add_view(0, v.a), "");
  ASSERT_EQ(s.add_view(1, v.b), "");
  std::atomic<bool> cancel{false};
  int calls = 0;
  const auto r = s.train([&](int, int, double, int) { cancel = ++calls == 1; }, &cancel);
  EXPECT_FALSE(r.has_value());
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(s.latest().has_value());
}

TEST(MappingSession, SettingsAreValidated) {
  MappingSettings s;
  s.min_views = 0;
  EXPECT_EQ(s.validate(), "min_views must be >= 1");
  EXPECT_THROW(MappingSession("ep", s), std::invalid_argument);
  s = MappingSettings{};
  EXPECT_EQ(s.validate(), "");
  s.seed_alpha_threshold = 2.0;
  EXPECT_EQ(s.validate(), "seed_alpha_threshold must be in [0, 1]");
  s = MappingSettings{};
  s.opacity_reset_at = s.steps_per_view;
  EXPECT_EQ(s.validate(), "opacity_reset_at must be in [0, steps_per_view)");
}

// The opacity reset once per fit: the session's trainer resets every steps_per_view steps, at
// opacity_reset_at of each, and the map it publishes is not the one without the reset.
TEST(MappingSession, OpacityResetOncePerViewsFit) {
  MappingSettings s = fast_settings(60);
  EXPECT_EQ(s.trainer_settings().opacity_reset_every, 0);
  s.opacity_reset_at = 20;
  const MapTrainerSettings t = s.trainer_settings();
  EXPECT_EQ(t.opacity_reset_every, 60);
  EXPECT_EQ(t.opacity_reset_at, 20);
  const Views v = make_views();
  auto run = [&](const MappingSettings& settings) {
    MappingSession session("ep", settings);
    EXPECT_EQ(session.add_view(0, v.a), "");
    EXPECT_EQ(session.add_view(1, v.b), "");
    return *session.train();
  };
  const MapVersion with = run(s), without = run(fast_settings(60));
  EXPECT_FALSE(bitwise_equal(with.map, without.map));
  // 40 steps after the reset to 0.01 (logit -4.6) the opacities are still far below the others'.
  const auto max_logit = [](const splat::GaussianMap& m) { return m.opacity_logits.maxCoeff(); };
  EXPECT_LT(max_logit(with.map), max_logit(without.map));
}

TEST(DownsampleFrame, AveragesBlocksScalesIntrinsicsAndDropsDepthAcrossEdges) {
  camera::PinholeCamera cam;
  cam.width = 4;
  cam.height = 2;
  cam.fx = cam.fy = 4;
  cam.cx = 2;
  cam.cy = 1;
  TrainingFrame f = TrainingFrame::blank(cam, geometry::Pose::Identity());
  // Left block: depths 0.50..0.51 (flat), rgb 0 and 1 alternating, mask 1 on one pixel.
  // Right block: one pixel at 0.9 m (an edge), one ignored pixel.
  const float depth[8] = {0.50f, 0.51f, 0.6f, 0.9f, 0.505f, 0.50f, 0.6f, 0.0f};
  for (int i = 0; i < 8; ++i) {
    f.depth_m[i] = depth[i];
    for (int k = 0; k < 3; ++k) f.rgb[3 * i + k] = i % 2 ? 1.0f : 0.0f;
  }
  f.target_mask[0] = 1.0f;
  TrainingFrame with_ignore = f;
  with_ignore.ignore_mask.assign(8, 0);
  with_ignore.ignore_mask[7] = 1;
  ASSERT_EQ(with_ignore.validate(), "");

  const TrainingFrame d = downsample_frame(f, 2);
  EXPECT_EQ(d.camera.width, 2);
  EXPECT_EQ(d.camera.height, 1);
  EXPECT_DOUBLE_EQ(d.camera.fx, 2.0);
  EXPECT_DOUBLE_EQ(d.camera.cx, 1.0);
  EXPECT_DOUBLE_EQ(d.camera.cy, 0.5);
  EXPECT_FLOAT_EQ(d.rgb[0], 0.5f);
  EXPECT_FLOAT_EQ(d.target_mask[0], 0.25f);
  EXPECT_NEAR(d.depth_m[0], (0.50 + 0.51 + 0.505 + 0.50) / 4, 1e-6);
  EXPECT_EQ(d.depth_m[1], 0.0f);  // 0.6 vs 0.9: across an edge, and one pixel has no return
  EXPECT_TRUE(d.ignore_mask.empty());

  const TrainingFrame di = downsample_frame(with_ignore, 2);
  ASSERT_EQ(di.ignore_mask.size(), 2u);
  EXPECT_EQ(di.ignore_mask[0], 0);
  EXPECT_EQ(di.ignore_mask[1], 1);
  EXPECT_EQ(di.rgb[3], 0.0f);
  EXPECT_EQ(downsample_frame(f, 1).rgb, f.rgb);
  EXPECT_THROW(downsample_frame(f, 3), std::invalid_argument);  // 4x2 / 3 leaves no row
  TrainingFrame ignored_with_depth = with_ignore;
  ignored_with_depth.ignore_mask[0] = 1;
  EXPECT_EQ(ignored_with_depth.validate(), "pixel 0 is ignored but has a depth return");
}

TEST(MapTrainer, IgnoredPixelsDoNotPullTheMapTowardsTheirColour) {
  const splat::GaussianMap gt = ground_truth();
  const TrainingFrame truth = view_of(gt, 0.0, 0.0);
  // Paint a 12 x 12 patch red and drop its depth, once marked ignored and once not.
  TrainingFrame painted = truth, ignored = truth;
  ignored.ignore_mask.assign(truth.depth_m.size(), 0);
  for (int r = 18; r < 30; ++r) {
    for (int c = 18; c < 30; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * kSize + c;
      for (TrainingFrame* f : {&painted, &ignored}) {
        f->rgb[3 * i] = 1.0f;
        f->rgb[3 * i + 1] = f->rgb[3 * i + 2] = 0.0f;
        f->depth_m[i] = 0.0f;
      }
      ignored.ignore_mask[i] = 1;
    }
  }
  auto red_excess_in_patch = [&](const TrainingFrame& frame) {
    MapTrainerSettings s;
    s.adam.scene_extent_m = 0.5;
    s.adam.colors_lr = 2e-2;
    s.refine_every = 1000;
    MapTrainer trainer(gt, s);
    trainer.add_frame(frame);
    trainer.train(150);
    splat::SplatRenderer renderer(splat::RenderSettings{1});
    splat::RenderImages img;
    renderer.render(trainer.map(), truth.camera, truth.world_T_camera, img);
    double excess = 0.0;
    for (int r = 20; r < 28; ++r)
      for (int c = 20; c < 28; ++c) {
        const std::size_t i = static_cast<std::size_t>(r) * kSize + c;
        excess += (img.rgb[3 * i] - truth.rgb[3 * i]) - (img.rgb[3 * i + 1] - truth.rgb[3 * i + 1]);
      }
    return excess / 64.0;
  };
  const double painted_excess = red_excess_in_patch(painted), ignored_excess = red_excess_in_patch(ignored);
  EXPECT_GT(painted_excess, 0.2);           // supervised red: the patch turns red
  EXPECT_LT(std::abs(ignored_excess), 0.05);  // ignored: it keeps the truth's colour
}

}  // namespace
}  // namespace agdds::mapping
