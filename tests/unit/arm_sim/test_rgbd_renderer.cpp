#include <gtest/gtest.h>

#include <cmath>

#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/arm_sim/scene_rendering.hpp"

namespace agdds::arm_sim {
namespace {

camera::PinholeCamera default_camera() { return camera::PinholeCamera::from_horizontal_fov(320, 240, M_PI / 2); }

Scene empty_scene() {
  Scene s;
  s.kind = "test";
  return s;
}

// A 10 cm box (object 3, the target) standing on the table at (0.5, 0).
Scene box_scene() {
  Scene s = empty_scene();
  SceneObject box;
  box.id = 3;
  box.model.render_mesh = robot::make_box_mesh({0.1, 0.1, 0.1}, 2);
  box.world_T_object.translation() = Eigen::Vector3d(0.5, 0.0, 0.05);
  s.objects.push_back(box);
  s.target_id = 3;
  return s;
}

TEST(RgbdRenderer, GivenACameraLookingDownAtTheTableThenDepthIsTheHeightEverywhere) {
  const auto cam = default_camera();
  const Pose cam_pose = geometry::look_at({0.5, 0.0, 0.5}, {0.5, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  const RgbdFrame f = render_scene(empty_scene(), cam, cam_pose);
  ASSERT_EQ(f.width, 320);
  ASSERT_EQ(f.height, 240);
  EXPECT_EQ(f.rgb.size(), 320u * 240u * 3u);
  EXPECT_EQ(f.depth_m.size(), 320u * 240u);
  EXPECT_DOUBLE_EQ(f.valid_depth_ratio(), 1.0);  // the table fills the 90 deg view from 0.5 m
  for (float d : f.depth_m) ASSERT_NEAR(d, 0.5f, 1e-5f);
  for (auto id : f.instance) ASSERT_EQ(id, kInstanceTable);
}

TEST(RgbdRenderer, GivenAnObliqueViewThenEveryTablePixelHasTheRayPlaneDepth) {
  const auto cam = default_camera();
  const Eigen::Vector3d eye(0.1, -0.2, 0.45);
  const Pose cam_pose = geometry::look_at(eye, {0.5, 0.1, 0.0});
  const RgbdFrame f = render_scene(empty_scene(), cam, cam_pose);
  int checked = 0;
  for (int r = 0; r < f.height; r += 7) {
    for (int c = 0; c < f.width; c += 7) {
      const int i = r * f.width + c;
      if (f.instance[i] != kInstanceTable) continue;
      // Optical-axis depth of the pixel ray's hit with the plane z = 0.
      const Eigen::Vector3d d_cam = cam.unproject_pixel(c, r, 1.0);
      const Eigen::Vector3d d_world = cam_pose.linear() * d_cam;
      const double z = -eye.z() / d_world.z();
      ASSERT_NEAR(f.depth_m[i], z, 2e-4 * z) << "pixel " << c << "," << r;
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

TEST(RgbdRenderer, GivenABoxUnderTheCameraThenItsTopIsAtTheAnalyticDepthAndMasked) {
  const Scene s = box_scene();
  const auto cam = default_camera();
  const RgbdFrame f = render_scene(s, cam, geometry::look_at({0.5, 0.0, 0.6}, {0.5, 0.0, 0.0}, Eigen::Vector3d::UnitX()));
  const int centre = 120 * 320 + 160;
  EXPECT_NEAR(f.depth_m[centre], 0.5f, 1e-5f);
  EXPECT_EQ(f.instance[centre], kInstanceFirstObject + 3);
  EXPECT_EQ(f.target_mask[centre], 255);
  // The box top spans 0.1 m at 0.5 m: fx * 0.1 / 0.5 = 32 pixels across.
  int masked = 0;
  for (auto m : f.target_mask) masked += m == 255;
  EXPECT_NEAR(masked, 32 * 32, 2 * 32 + 2);
}

TEST(RgbdRenderer, GivenAPileThenMostPixelsReturnDepthAndTheTargetIsVisibleWithSeededNoise) {
  SceneOptions five;
  five.object_count = 5;
  const Scene s = generate_pile_scene(3, five);
  const auto cam = default_camera();
  const Pose view = geometry::look_at(s.workspace_centre_m + Eigen::Vector3d(-0.3, 0.0, 0.35), s.workspace_centre_m);
  const RgbdFrame clean = render_scene(s, cam, view);
  EXPECT_GT(clean.valid_depth_ratio(), 0.6);
  int target = 0;
  for (auto m : clean.target_mask) target += m != 0;
  EXPECT_GT(target, 20);
  SceneRenderOptions noisy;
  noisy.noise = {0.005, 42};
  const RgbdFrame n1 = render_scene(s, cam, view, noisy), n2 = render_scene(s, cam, view, noisy);
  EXPECT_EQ(n1.depth_m, n2.depth_m);
  EXPECT_NE(n1.depth_m, clean.depth_m);
}

// Grasp pictures: a translucent hand shows the target behind it, outlined; depth and ids stay.
TEST(RgbdRenderer, GivenATranslucentRobotThenTheTargetShowsThroughItAndItsOutlineIsDark) {
  const Scene s = box_scene();
  const robot::TriangleMesh plate = robot::make_box_mesh({0.04, 0.04, 0.01}, 1);
  SceneRenderOptions opaque;
  Pose plate_pose = Pose::Identity();
  plate_pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.3);
  opaque.extra_items.push_back({&plate, plate_pose, Eigen::Vector3f(0.2f, 0.2f, 0.9f), kInstanceRobot});
  SceneRenderOptions translucent = opaque;
  translucent.robot_opacity = 0.4f;
  const auto cam = default_camera();
  const Pose view = geometry::look_at({0.5, 0.0, 0.6}, {0.5, 0.0, 0.0}, Eigen::Vector3d::UnitX());
  const RgbdFrame hidden = render_scene(s, cam, view, opaque), seen = render_scene(s, cam, view, translucent);
  const RgbdFrame bare = render_scene(s, cam, view);
  const size_t centre = 120 * 320 + 160;
  ASSERT_EQ(hidden.instance[centre], kInstanceRobot);
  EXPECT_EQ(seen.depth_m, hidden.depth_m);
  EXPECT_EQ(seen.instance, hidden.instance);
  EXPECT_EQ(seen.target_mask, hidden.target_mask);
  for (int c = 0; c < 3; ++c) {
    const double expected = 0.4 * hidden.rgb[3 * centre + c] + 0.6 * bare.rgb[3 * centre + c];
    EXPECT_NEAR(seen.rgb[3 * centre + c], expected, 1.0) << "channel " << c;
  }
  int changed = 0;
  for (int c = 0; c < 3; ++c) changed += std::abs(seen.rgb[3 * centre + c] - hidden.rgb[3 * centre + c]);
  EXPECT_GT(changed, 30) << "the box's colour shows through";
  // The plate's outline: the first robot pixel along the centre row.
  size_t edge = 120 * 320;
  while (seen.instance[edge] != kInstanceRobot) ++edge;
  EXPECT_EQ(seen.rgb[3 * edge], 30);
  EXPECT_NE(hidden.rgb[3 * edge], 30);
  // Outside the plate nothing changes.
  EXPECT_EQ(seen.rgb[0], hidden.rgb[0]);
  translucent.robot_opacity = 0.0f;
  EXPECT_THROW(render_scene(s, cam, view, translucent), std::invalid_argument);
}

TEST(RgbdRenderer, GivenTheRobotThenItAppearsInAViewFromTheSide) {
  const auto model = robot::RobotModel::from_urdf_file(std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf");
  const RobotAppearance looks(model);
  SceneRenderOptions o;
  o.robot = &looks;
  o.robot_q = model.neutral_q();
  const RgbdFrame f = render_scene(empty_scene(), default_camera(), geometry::look_at({0.3, -1.2, 0.6}, {0.1, 0.0, 0.4}), o);
  int robot = 0;
  for (auto id : f.instance) robot += id == kInstanceRobot;
  EXPECT_GT(robot, 1000);
}

TEST(RgbdRenderer, GivenAnInvalidCameraThenItThrows) {
  camera::PinholeCamera bad;
  EXPECT_THROW(render_scene(empty_scene(), bad, Pose::Identity()), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::arm_sim
