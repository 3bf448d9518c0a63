#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "agdds/view_selection/tsdf_grid.hpp"
#include "agdds/views/candidate_views.hpp"
#include "synthetic_scene.hpp"

namespace agdds::view_selection {
namespace {

const Eigen::Vector3d kCentre(0.5, 0.0, 0.03);

testing::BoxOnTable target_box() {
  testing::BoxOnTable scene;
  scene.box.min_m = kCentre - Eigen::Vector3d::Constant(0.03);
  scene.box.max_m = kCentre + Eigen::Vector3d::Constant(0.03);
  return scene;
}

camera::PinholeCamera small_camera() { return camera::PinholeCamera::from_horizontal_fov(80, 60, M_PI / 2); }

TEST(TsdfGrid, CoversTheBoxGrownByTheMargin) {
  TsdfSettings s;
  s.voxel_size_m = 0.01;
  s.margin_m = 0.05;
  const TsdfGrid grid(target_box().box, s);
  EXPECT_EQ(grid.dimensions(), Eigen::Vector3i(16, 16, 16));
  EXPECT_EQ(grid.voxel_count(), 16 * 16 * 16);
  EXPECT_EQ(grid.observed_count(), 0);
  EXPECT_LT((grid.bounds().min_m - (kCentre - Eigen::Vector3d::Constant(0.08))).norm(), 1e-12);
  const int index = grid.voxel_index(kCentre + Eigen::Vector3d(0.001, 0.001, 0.001));
  ASSERT_GE(index, 0);
  EXPECT_LT((grid.voxel_centre(index) - (kCentre + Eigen::Vector3d::Constant(0.005))).norm(), 1e-12);
  EXPECT_EQ(grid.voxel_index(kCentre + Eigen::Vector3d(0.2, 0, 0)), -1);
}

TEST(TsdfGrid, IntegrationMarksFreeSpaceAndTheSurfaceButNotWhatIsHidden) {
  const testing::BoxOnTable scene = target_box();
  TsdfGrid grid(scene.box, TsdfSettings{});
  // From straight above: the top face is at z = 0.06.
  const geometry::Pose above = views::sphere_view(kCentre, 0.4, 0.0, 0.0);
  grid.integrate(scene.view(small_camera(), above));
  const int in_front = grid.voxel_index(Eigen::Vector3d(0.5, 0.0, 0.09));
  const int just_below_top = grid.voxel_index(Eigen::Vector3d(0.5, 0.0, 0.058));
  const int hidden = grid.voxel_index(Eigen::Vector3d(0.5, 0.0, 0.02));
  ASSERT_GE(in_front, 0);
  EXPECT_GT(grid.weight(in_front), 0.0f);
  EXPECT_FLOAT_EQ(grid.signed_distance(in_front), 1.0f);
  EXPECT_GT(grid.weight(just_below_top), 0.0f);
  EXPECT_LT(grid.signed_distance(just_below_top), 0.0f);
  EXPECT_EQ(grid.weight(hidden), 0.0f) << "more than truncation_m behind the surface stays unobserved";
}

TEST(TsdfGrid, TheUnseenSideHasMoreUnobservedVoxels) {
  const testing::BoxOnTable scene = target_box();
  TsdfSettings s;
  s.ray_pixel_stride = 1;  // rays 1 cm apart at the box
  TsdfGrid grid(scene.box, s);
  const geometry::Pose seen_side = views::sphere_view(kCentre, 0.4, M_PI / 3, 0.0);
  grid.integrate(scene.view(small_camera(), seen_side));
  std::vector<std::uint32_t> stamp;
  const int again = grid.count_unobserved_hits(small_camera(), seen_side, scene.box, stamp);
  const int opposite =
      grid.count_unobserved_hits(small_camera(), views::sphere_view(kCentre, 0.4, M_PI / 3, M_PI), scene.box, stamp);
  EXPECT_GT(opposite, 50);
  EXPECT_LT(again, opposite / 10) << again << " vs " << opposite;
  // The scratch carries nothing over between calls.
  std::vector<std::uint32_t> fresh;
  EXPECT_EQ(grid.count_unobserved_hits(small_camera(), seen_side, scene.box, fresh), again);
  // Counting stops at the box: a box that excludes the target counts nothing there.
  AxisBox empty_region;
  empty_region.min_m = kCentre + Eigen::Vector3d(0.0, 0.0, 0.2);
  empty_region.max_m = kCentre + Eigen::Vector3d(0.01, 0.01, 0.21);
  EXPECT_EQ(grid.count_unobserved_hits(small_camera(), seen_side, empty_region, stamp), 0);
}

TEST(TsdfGrid, ACountIsTheNumberOfDistinctVoxels) {
  // Nothing observed: every voxel of the box that a ray crosses counts once, however many rays cross it.
  const testing::BoxOnTable scene = target_box();
  TsdfSettings s;
  s.ray_pixel_stride = 1;
  const TsdfGrid grid(scene.box, s);
  std::vector<std::uint32_t> stamp;
  const geometry::Pose above = views::sphere_view(kCentre, 0.4, 0.0, 0.0);
  // Rays 2.3 mm apart at the box, closer than the 5 mm voxels.
  const camera::PinholeCamera fine = camera::PinholeCamera::from_horizontal_fov(320, 240, M_PI / 2);
  const int all_in_view = grid.count_unobserved_hits(fine, above, scene.box, stamp);
  const int box_voxels = 12 * 12 * 12;  // 6 cm at 5 mm, aligned with the grid (margin 0.1 m = 20 voxels)
  EXPECT_EQ(all_in_view, box_voxels);
}

TEST(TsdfGrid, RefusesBadSettingsAndInput) {
  TsdfSettings s;
  s.voxel_size_m = 0.0;
  EXPECT_THROW(TsdfGrid(target_box().box, s), std::invalid_argument);
  s = TsdfSettings{};
  s.max_voxels = 10;
  EXPECT_THROW(TsdfGrid(target_box().box, s), std::invalid_argument);
  AxisBox inverted;
  inverted.min_m = Eigen::Vector3d::Ones();
  EXPECT_FALSE(inverted.validate().empty());
  EXPECT_THROW(TsdfGrid(inverted, TsdfSettings{}), std::invalid_argument);
  TsdfGrid grid(target_box().box, TsdfSettings{});
  DepthView wrong = target_box().view(small_camera(), views::sphere_view(kCentre, 0.4, 0.0, 0.0));
  wrong.depth_m.pop_back();
  EXPECT_THROW(grid.integrate(wrong), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::view_selection
