#include <gtest/gtest.h>

#include <cmath>

#include "agdds/views/candidate_views.hpp"

namespace agdds::views {
namespace {

const Eigen::Vector3d kCentre(0.5, 0.05, 0.03);

// Checks that a view sits on the sphere, looks at the centre and keeps the image x axis level.
void expect_looks_at_centre(const geometry::Pose& T, double radius) {
  const Eigen::Vector3d eye = T.translation();
  EXPECT_NEAR((eye - kCentre).norm(), radius, 1e-9);
  EXPECT_LT((T.linear().col(2) - (kCentre - eye).normalized()).norm(), 1e-9);
  EXPECT_NEAR(T.linear().col(0).z(), 0.0, 1e-9) << "image x axis must be horizontal";
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-9);
}

TEST(CandidateViews, SphereViewPlacesTheCameraAtPolarAndAzimuth) {
  const geometry::Pose T = sphere_view(kCentre, 0.4, M_PI / 6, M_PI / 2);
  expect_looks_at_centre(T, 0.4);
  const Eigen::Vector3d d = T.translation() - kCentre;
  EXPECT_NEAR(std::acos(d.z() / d.norm()), M_PI / 6, 1e-9);
  EXPECT_NEAR(std::atan2(d.y(), d.x()), M_PI / 2, 1e-9);
  EXPECT_LT(T.linear().col(1).z(), 0.0) << "image down must point downwards in the world";
}

TEST(CandidateViews, StraightAboveIsWellDefined) {
  const geometry::Pose T = sphere_view(kCentre, 0.3, 0.0, 0.0);
  EXPECT_LT((T.translation() - (kCentre + Eigen::Vector3d(0, 0, 0.3))).norm(), 1e-12);
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-9);
}

TEST(CandidateViews, CandidatesFollowTheReferenceRangesAndAreSeeded) {
  std::mt19937 a(7), b(7);
  const auto views = sample_candidate_views(kCentre, 192, a);
  const auto again = sample_candidate_views(kCentre, 192, b);
  ASSERT_EQ(views.size(), 192u);
  for (size_t i = 0; i < views.size(); ++i) {
    EXPECT_TRUE(views[i].isApprox(again[i])) << "same seed, same candidates";
    const Eigen::Vector3d d = views[i].translation() - kCentre;
    const double r = d.norm(), polar = std::acos(d.z() / r);
    double az = std::atan2(d.y(), d.x());
    if (az < 0) az += 2 * M_PI;
    EXPECT_GE(r, 0.3 - 1e-9);
    EXPECT_LE(r, 0.5 + 1e-9);
    EXPECT_LE(polar, M_PI / 3 + 1e-9);
    if (polar > 1e-3) {  // azimuth is meaningless straight above
      EXPECT_GE(az, M_PI / 8 - 1e-9);
      EXPECT_LE(az, 15 * M_PI / 8 + 1e-9);
    }
    EXPECT_LT((views[i].linear().col(2) - (-d).normalized()).norm(), 1e-9);
  }
}

TEST(CandidateViews, EpisodeFixedViewsSpreadOverTheRobotsSide) {
  const auto two = episode_fixed_views(kCentre, 2, 0.4, 35 * M_PI / 180);
  ASSERT_EQ(two.size(), 2u);
  expect_looks_at_centre(two[0], 0.4);
  EXPECT_GT(two[0].translation().y() - kCentre.y(), 0.39 * std::sin(35 * M_PI / 180)) << "first at azimuth pi/2 (+y)";
  EXPECT_LT(two[1].translation().y() - kCentre.y(), -0.39 * std::sin(35 * M_PI / 180)) << "second at 3 pi/2 (-y)";
  const auto one = episode_fixed_views(kCentre, 1, 0.4, 35 * M_PI / 180);
  EXPECT_LT(one[0].translation().x(), kCentre.x()) << "a single view at azimuth pi, on the robot's side";
  EXPECT_THROW(episode_fixed_views(kCentre, 0, 0.4, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::views
