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

TEST(PinholeCamera, UnprojectInvertsProject) {
  const PinholeCamera c = PinholeCamera::from_horizontal_fov(160, 160, 1.2);
  const Eigen::Vector3d p(0.03, -0.07, 0.41);
  const Eigen::Vector2d uv = c.project(p);
  EXPECT_LT((c.unproject(uv.x(), uv.y(), p.z()) - p).norm(), 1e-12);
  // Pixel centres: pixel (cx - 0.5, cy - 0.5) looks straight down the optical axis.
  const Eigen::Vector3d ray = c.pixel_ray(79, 79);
  EXPECT_LT((ray - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
}

TEST(PinholeCamera, ValidateNamesTheProblem) {
  PinholeCamera c;
  EXPECT_NE(c.validate().find("image size"), std::string::npos);
  c = PinholeCamera::from_horizontal_fov(64, 48, 1.0);
  c.fx = 0;
  EXPECT_NE(c.validate().find("focal"), std::string::npos);
}
