#include <gtest/gtest.h>

#include <cmath>

#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/validate.hpp"

namespace agdds::msg_convert {
namespace {

msg::RgbdFrame small_frame(int w = 8, int h = 6) {
  msg::RgbdFrame f;
  f.intrinsics(to_msg(camera::PinholeCamera::from_horizontal_fov(w, h, M_PI / 2)));
  f.camera_pose(to_msg(geometry::Pose::Identity()));
  f.rgb().assign(3 * w * h, 100);
  f.depth_m().assign(w * h, 0.5f);
  f.target_mask().assign(w * h, 0);
  return f;
}

TEST(Convert, PoseRoundTripsThroughTheMessage) {
  const geometry::Pose p = geometry::look_at({0.4, -0.2, 0.5}, {0.5, 0.0, 0.05});
  const geometry::Pose back = to_pose(to_msg(p));
  EXPECT_LT((back.matrix() - p.matrix()).norm(), 1e-12);
}

TEST(Convert, IntrinsicsRoundTrip) {
  auto c = camera::PinholeCamera::from_horizontal_fov(320, 240, 1.2);
  auto back = to_camera(to_msg(c));
  EXPECT_EQ(back.width, 320);
  EXPECT_DOUBLE_EQ(back.fx, c.fx);
  EXPECT_DOUBLE_EQ(back.far_m, c.far_m);
}

TEST(Validate, AcceptsAWellFormedFrame) { EXPECT_EQ(validate_rgbd_frame(small_frame()), ""); }

TEST(Validate, RejectsNanDepthWithItsPixel) {
  auto f = small_frame();
  f.depth_m()[9] = NAN;
  const auto why = validate_rgbd_frame(f);
  EXPECT_NE(why.find("depth_m[9]"), std::string::npos) << why;
  EXPECT_NE(why.find("row 1, col 1"), std::string::npos) << why;
}

TEST(Validate, RejectsWrongSizesZeroIntrinsicsAndBadPoses) {
  auto f = small_frame();
  f.rgb().resize(10);
  EXPECT_NE(validate_rgbd_frame(f).find("rgb has 10 values, expected 144 (8x6)"), std::string::npos);
  f = small_frame();
  f.intrinsics().fx(0);
  EXPECT_NE(validate_rgbd_frame(f).find("focal"), std::string::npos);
  f = small_frame();
  f.camera_pose().orientation().w(2.0);
  EXPECT_NE(validate_rgbd_frame(f).find("unit quaternion"), std::string::npos);
  f = small_frame();
  f.camera_pose().position().x(INFINITY);
  EXPECT_NE(validate_rgbd_frame(f).find("not finite"), std::string::npos);
  f = small_frame();
  f.depth_m().assign(48, 0.f);
  EXPECT_NE(validate_rgbd_frame(f).find("no valid"), std::string::npos);
  f = small_frame();
  f.target_mask()[0] = 7;
  EXPECT_NE(validate_rgbd_frame(f).find("0 or 1"), std::string::npos);
}

}  // namespace
}  // namespace agdds::msg_convert
