#include <gtest/gtest.h>

#include <cmath>

#include "agdds/camera/pinhole_camera.hpp"

using agdds::camera::PinholeCamera;

TEST(PinholeCamera, NinetyDegreeFovPutsImageEdgeAtFortyFiveDegrees) {
  const PinholeCamera c = PinholeCamera::from_horizontal_fov(320, 240, M_PI / 2);
  EXPECT_DOUBLE_EQ(c.fx, 160.0);
  EXPECT_DOUBLE_EQ(c.cx, 160.0);
  const Eigen::Vector2d edge = c.project(Eigen::Vector3d(1.0, 0.0, 1.0));
  EXPECT_DOUBLE_EQ(edge.x(), 320.0);
  EXPECT_TRUE(c.validate().empty()) << c.validate();
}

TEST(PinholeCamera, HorizontalFovReturnsTheFieldOfViewItWasMadeWith) {
  for (const double fov : {0.3, 1.2, M_PI / 2, 2.5})
    EXPECT_NEAR(PinholeCamera::from_horizontal_fov(321, 200, fov).horizontal_fov(), fov, 1e-12) << fov;
}

TEST(PinholeCamera, UnprojectInvertsProject) {
  const PinholeCamera c = PinholeCamera::from_horizontal_fov(160, 160, 1.2);
  const Eigen::Vector3d p(0.03, -0.07, 0.41);
  const Eigen::Vector2d uv = c.project(p);
  EXPECT_LT((c.unproject(uv.x(), uv.y(), p.z()) - p).norm(), 1e-12);
  // Pixel centres are at +0.5: the corner pixels of an even-sized image are mirror images.
  const Eigen::Vector3d a = c.pixel_ray(0, 0), b = c.pixel_ray(159, 159);
  EXPECT_NEAR(a.x(), -b.x(), 1e-12);
  EXPECT_NEAR(a.y(), -b.y(), 1e-12);
  EXPECT_LT((c.unproject(c.cx, c.cy, 1.0) - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST(PinholeCamera, ValidateNamesTheProblem) {
  PinholeCamera c;
  EXPECT_NE(c.validate().find("image size"), std::string::npos);
  c = PinholeCamera::from_horizontal_fov(64, 48, 1.0);
  c.fx = 0;
  EXPECT_NE(c.validate().find("focal"), std::string::npos);
}
