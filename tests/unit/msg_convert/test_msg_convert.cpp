#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/map_convert.hpp"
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

namespace agdds {

TEST(MapConvert, RoundTripKeepsEveryParameterInRowOrder) {
  splat::GaussianMap map;
  map.resize(3);
  for (int i = 0; i < 3; ++i) {
    map.means.row(i) << 0.1f * i, 0.2f * i + 1, -0.3f * i;
    map.log_scales(i) = -4.0f - i;
    map.opacity_logits(i) = 0.5f * i;
    map.colors.row(i) << 1.0f + i, 2.0f + i, 3.0f + i;
    map.target_logits(i) = -1.0f + i;
  }
  msg::GaussianMap m;
  msg_convert::fill_map_arrays(map, m);
  ASSERT_EQ(m.num_gaussians(), 3u);
  ASSERT_EQ(m.means().size(), 9u);
  EXPECT_FLOAT_EQ(m.means()[3], 0.1f);  // x of row 1
  EXPECT_FLOAT_EQ(m.means()[4], 1.2f);  // y of row 1
  EXPECT_FLOAT_EQ(m.colors()[8], 5.0f);  // b of row 2
  EXPECT_EQ(msg_convert::validate_gaussian_map(m), "");
  const splat::GaussianMap back = msg_convert::to_splat_map(m);
  EXPECT_EQ(back.means, map.means);
  EXPECT_EQ(back.log_scales, map.log_scales);
  EXPECT_EQ(back.opacity_logits, map.opacity_logits);
  EXPECT_EQ(back.colors, map.colors);
  EXPECT_EQ(back.target_logits, map.target_logits);
}

TEST(MapConvert, RejectsWrongSizesAndNonFiniteValuesWithTheReason) {
  splat::GaussianMap map;
  map.set_zero(2);
  msg::GaussianMap m;
  msg_convert::fill_map_arrays(map, m);
  m.colors().pop_back();
  EXPECT_EQ(msg_convert::validate_gaussian_map(m), "colors has 5 values, expected 6");
  EXPECT_THROW(msg_convert::to_splat_map(m), std::invalid_argument);
  msg_convert::fill_map_arrays(map, m);
  m.log_scales()[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(msg_convert::validate_gaussian_map(m), "log_scales[1] = nan is not finite");
}

}  // namespace agdds
