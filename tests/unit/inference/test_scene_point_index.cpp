// The grid visits exactly the points within the cutoff (compared with brute force), in a fixed order.

#include <gtest/gtest.h>

#include <set>

#include "agdds/inference/scene_point_index.hpp"
#include "inference_test_scenes.hpp"

namespace agdds::inference {
namespace {

TEST(ScenePointIndex, VisitsExactlyThePointsWithinTheCutoff) {
  const ScenePoints s = test::synthetic_scene(300, 300);
  const ScenePointIndex index(s, 0.02);  // the largest cutoff allowed: 2 cells
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    for (PointSet set : {PointSet::kTarget, PointSet::kBackground}) {
      const Eigen::Matrix3Xd& P = set == PointSet::kTarget ? s.target : s.background;
      std::set<int> expected, seen;
      for (int j = 0; j < P.cols(); ++j)
        if ((P.col(j) - q).squaredNorm() < 0.04 * 0.04) expected.insert(j);
      index.for_each_near(set, q, 0.04 * 0.04, [&](int column, const Eigen::Vector3d& p, double d2) {
        EXPECT_TRUE(seen.insert(column).second);
        EXPECT_EQ(p, P.col(column));
        EXPECT_NEAR(d2, (p - q).squaredNorm(), 1e-15);
      });
      EXPECT_EQ(seen, expected);
    }
  }
}

TEST(ScenePointIndex, EmptySetsAndFarQueriesVisitNothing) {
  ScenePoints s;
  const ScenePointIndex index(s, 0.04);
  int visits = 0;
  index.for_each_near(PointSet::kTarget, Eigen::Vector3d::Zero(), 1.0, [&](int, const Eigen::Vector3d&, double) { ++visits; });
  const ScenePoints t = test::synthetic_scene(10, 10);
  const ScenePointIndex far(t, 0.04);
  far.for_each_near(PointSet::kTarget, Eigen::Vector3d(5, 5, 5), 0.0016, [&](int, const Eigen::Vector3d&, double) { ++visits; });
  EXPECT_EQ(visits, 0);
}

TEST(ScenePointIndex, GivenPointsKilometresApartThenCellsGrowAndQueriesStayExact) {
  ScenePoints s = test::synthetic_scene(20, 20);
  s.background.col(0) = Eigen::Vector3d(3000.0, -2000.0, 1000.0);
  const ScenePointIndex index(s, 0.02);
  EXPECT_GT(index.cell_size_m(), 0.02);
  std::set<int> seen;
  index.for_each_near(PointSet::kBackground, s.background.col(0), 1e-6, [&](int column, const Eigen::Vector3d&, double) {
    seen.insert(column);
  });
  EXPECT_EQ(seen, std::set<int>{0});
}

TEST(ScenePointIndex, NonFinitePointIsRefused) {
  ScenePoints s = test::synthetic_scene(10, 10);
  s.background(1, 3) = NAN;
  EXPECT_THROW(ScenePointIndex(s, 0.04), std::invalid_argument);
  EXPECT_THROW(ScenePointIndex(test::synthetic_scene(10, 10), 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::inference
