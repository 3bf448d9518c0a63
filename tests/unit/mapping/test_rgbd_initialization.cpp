// Initialisation from RGB-D: a plane seen from above gives one Gaussian per occupied voxel on the
// plane, with the expected count per voxel size and the parameters of the pixels it came from;
// and a short training run from it (render, loss, backward, Adam) lowers the loss.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "agdds/mapping/adam.hpp"
#include "agdds/mapping/rgbd_initialization.hpp"
#include "agdds/mapping/training_loss.hpp"
#include "agdds/splat/splat_renderer.hpp"

namespace agdds::mapping {
namespace {

// The plane z = kPlaneZ: mid-voxel for voxels of 1/16 m and inside the voxel [0, v) for 1/8 and 1/4.
constexpr double kPlaneZ = 0.03125;

// 64 x 64 camera, fx = fy = 64, 1 m above the plane looking straight down: it sees the square
// [-0.5, 0.5]^2 with pixel centres 1/64 m apart, never on a voxel boundary.
TrainingFrame plane_from_above() {
  camera::PinholeCamera cam;
  cam.width = cam.height = 64;
  cam.fx = cam.fy = 64.0;
  cam.cx = cam.cy = 32.0;
  geometry::Pose pose = geometry::Pose::Identity();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitX();   // camera x = world x
  R.col(1) = -Eigen::Vector3d::UnitY();  // camera y (down in the image) = world -y
  R.col(2) = -Eigen::Vector3d::UnitZ();  // viewing direction = world -z
  pose.linear() = R;
  pose.translation() = Eigen::Vector3d(0, 0, kPlaneZ + 1.0);
  TrainingFrame f = TrainingFrame::blank(cam, pose);
  for (int r = 0; r < 64; ++r) {
    for (int c = 0; c < 64; ++c) {
      const std::size_t i = static_cast<std::size_t>(r) * 64 + c;
      f.depth_m[i] = 1.0f;
      f.rgb[3 * i] = 0.8f;
      f.rgb[3 * i + 1] = 0.25f + 0.5f * (c / 63.0f);
      f.rgb[3 * i + 2] = 0.1f;
      f.target_mask[i] = c < 32 ? 1.0f : 0.0f;  // world x < 0 is the target
    }
  }
  return f;
}

struct VoxelCase {
  double voxel_m;
  int expected_count;
};

class PlaneFromAbove : public ::testing::TestWithParam<VoxelCase> {};

TEST_P(PlaneFromAbove, GaussiansOnThePlaneWithTheExpectedCount) {
  const VoxelCase vc = GetParam();
  RgbdInitSettings s;
  s.voxel_size_m = vc.voxel_m;
  const splat::GaussianMap map = initialize_from_rgbd({plane_from_above()}, s);
  ASSERT_EQ(map.size(), vc.expected_count);
  EXPECT_TRUE(map.validate().empty());
  const double v = vc.voxel_m;
  for (int i = 0; i < map.size(); ++i) {
    const Eigen::Vector3d mu = map.means.row(i).cast<double>().transpose();
    EXPECT_NEAR(mu.z(), kPlaneZ, 1e-6);
    // Each voxel holds a full, symmetric block of pixels, so the centroid is the voxel's centre.
    EXPECT_NEAR(std::fmod(mu.x() / v + 100.0, 1.0), 0.5, 1e-4) << i;
    EXPECT_NEAR(std::fmod(mu.y() / v + 100.0, 1.0), 0.5, 1e-4) << i;
    EXPECT_NEAR(map.log_scales[i], std::log(0.5 * v), 1e-6);
    EXPECT_NEAR(map.opacity_logits[i], std::log(0.9 / 0.1), 1e-6);
    EXPECT_NEAR(0.5 + splat::kShC0 * map.colors(i, 0), 0.8, 1e-5);
    EXPECT_NEAR(0.5 + splat::kShC0 * map.colors(i, 2), 0.1, 1e-5);
    // The green ramp averages over the voxel's columns: its centre column's value.
    const double col_centre = (mu.x() + 0.5) * 64.0 - 0.5;
    EXPECT_NEAR(0.5 + splat::kShC0 * map.colors(i, 1), 0.25 + 0.5 * col_centre / 63.0, 1e-4);
    const double p = 1.0 / (1.0 + std::exp(-map.target_logits[i]));
    EXPECT_NEAR(p, mu.x() < 0 ? 0.99 : 0.01, 1e-5);
  }
}

INSTANTIATE_TEST_SUITE_P(VoxelSizes, PlaneFromAbove,
                         ::testing::Values(VoxelCase{0.25, 16}, VoxelCase{0.125, 64}, VoxelCase{0.0625, 256},
                                           VoxelCase{1.0 / 64.0, 4096}));

TEST(RgbdInitialization, InvalidDepthIsSkippedAndFramesMerge) {
  TrainingFrame f = plane_from_above();
  // Remove every return of the top-left 16 x 16 pixel block: exactly one voxel of 0.25 m.
  for (int r = 0; r < 16; ++r)
    for (int c = 0; c < 16; ++c) f.depth_m[static_cast<std::size_t>(r) * 64 + c] = (r + c) % 2 ? 0.0f : std::nanf("");
  RgbdInitSettings s;
  s.voxel_size_m = 0.25;
  EXPECT_EQ(initialize_from_rgbd({f}, s).size(), 15);
  // The same view twice fills the same voxels; the full view adds the missing one.
  EXPECT_EQ(initialize_from_rgbd({f, f}, s).size(), 15);
  EXPECT_EQ(initialize_from_rgbd({f, plane_from_above()}, s).size(), 16);
  // Beyond the camera's far limit does not count either.
  TrainingFrame far = plane_from_above();
  far.camera.far_m = 0.5;
  EXPECT_EQ(initialize_from_rgbd({far}, s).size(), 0);
  EXPECT_EQ(initialize_from_rgbd({}, s).size(), 0);
}

TEST(RgbdInitialization, SpacingFollowsThePixelFootprintWhenCoarser) {
  RgbdInitSettings s;
  s.voxel_size_m = 0.001;  // finer than the 1/64 m pixel footprint
  s.pixel_stride = 4;
  const splat::GaussianMap map = initialize_from_rgbd({plane_from_above()}, s);
  EXPECT_EQ(map.size(), 16 * 16);
  EXPECT_NEAR(map.log_scales[0], std::log(0.5 / 64.0), 1e-6);
}

TEST(RgbdInitialization, InvalidInputThrows) {
  RgbdInitSettings s;
  s.voxel_size_m = 0;
  EXPECT_THROW(initialize_from_rgbd({plane_from_above()}, s), std::invalid_argument);
  s = RgbdInitSettings{};
  s.opacity = 1.0;
  EXPECT_THROW(initialize_from_rgbd({plane_from_above()}, s), std::invalid_argument);
  TrainingFrame f = plane_from_above();
  f.rgb.pop_back();
  EXPECT_THROW(initialize_from_rgbd({f}, RgbdInitSettings{}), std::invalid_argument);
  f = plane_from_above();
  f.camera.fx = 0;
  EXPECT_THROW(initialize_from_rgbd({f}, RgbdInitSettings{}), std::invalid_argument);
  f = plane_from_above();
  f.world_T_camera.translation().x() = std::nan("");
  EXPECT_THROW(initialize_from_rgbd({f}, RgbdInitSettings{}), std::invalid_argument);
  s = RgbdInitSettings{};
  s.voxel_size_m = 1e-7;  // voxel coordinates beyond the hash's range
  EXPECT_THROW(initialize_from_rgbd({plane_from_above()}, s), std::out_of_range);
}

TEST(TrainingSmoke, AdamStepsLowerTheLossFromAPerturbedInitialisation) {
  const TrainingFrame frame = plane_from_above();
  RgbdInitSettings s;
  s.voxel_size_m = 1.0 / 32.0;
  splat::GaussianMap map = initialize_from_rgbd({frame}, s);
  ASSERT_EQ(map.size(), 32 * 32);
  map.colors.setZero();         // grey
  map.target_logits.setZero();  // undecided
  AdamSettings as;
  as.scene_extent_m = 1.0;
  GaussianAdam adam(as, map.size());
  splat::SplatRenderer renderer(splat::RenderSettings{1});
  TrainingLoss loss;
  splat::RenderImages img, dL;
  splat::GaussianGradient grad;
  double first = 0, last = 0;  // reference learning rates: colours move 2.5e-3 per step
  for (int step = 0; step < 200; ++step) {
    renderer.render(map, frame.camera, frame.world_T_camera, img);
    const LossTerms t = loss.evaluate(img, frame, dL);
    if (step == 0) first = t.total;
    last = t.total;
    renderer.backward(map, dL, grad);
    adam.step(map, grad);
  }
  EXPECT_LT(last, 0.7 * first) << "first " << first << " last " << last;
}

}  // namespace
}  // namespace agdds::mapping
