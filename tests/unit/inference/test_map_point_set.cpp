#include <gtest/gtest.h>

#include <random>

#include "agdds/inference/map_point_set.hpp"

namespace agdds::inference {
namespace {

// A 3 cm ball of target Gaussians at (0.5, 0, 0.03), a table of background Gaussians around it, a
// background far away, and a few target-coloured floaters 8 cm above the table.
splat::GaussianMap synthetic_map(int target_count = 3000) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Eigen::Vector3f> means;
  std::vector<float> target_logit, opacity_logit;
  auto add = [&](const Eigen::Vector3f& p, bool target, float opacity_logit_value = 2.0f) {
    means.push_back(p);
    target_logit.push_back(target ? 3.0f : -3.0f);
    opacity_logit.push_back(opacity_logit_value);
  };
  for (int i = 0; i < target_count; ++i) {
    Eigen::Vector3f d(u(rng), u(rng), u(rng));
    add(Eigen::Vector3f(0.5f, 0.0f, 0.03f) + 0.03f * d.normalized(), true);
  }
  for (int i = 0; i < 20000; ++i) add(Eigen::Vector3f(0.5f + 0.3f * u(rng), 0.3f * u(rng), 0.0f), false);
  for (int i = 0; i < 5; ++i) add(Eigen::Vector3f(0.6f + 0.005f * i, 0.05f, 0.08f), true);  // floaters
  for (int i = 0; i < 50; ++i) add(Eigen::Vector3f(0.5f, 0.0f, 0.03f) + 0.02f * Eigen::Vector3f(u(rng), u(rng), u(rng)), true, -4.0f);
  splat::GaussianMap map;
  map.set_zero(static_cast<int>(means.size()));
  for (std::size_t i = 0; i < means.size(); ++i) {
    map.means.row(static_cast<int>(i)) = means[i].transpose();
    map.target_logits(static_cast<int>(i)) = target_logit[i];
    map.opacity_logits(static_cast<int>(i)) = opacity_logit[i];
  }
  return map;
}

TEST(MapPointSet, GivenATargetBallOnATableThen512PointsEachCentredOnTheBallWithoutFloaters) {
  const splat::GaussianMap map = synthetic_map();
  const Expected<MapPointSet> r = extract_map_points(map);
  ASSERT_TRUE(r) << r.failure().reason;
  const MapPointSet& set = *r;
  EXPECT_EQ(set.points.target.cols(), 512);
  EXPECT_EQ(set.points.background.cols(), 512);
  EXPECT_LT((set.points.centre_world - Eigen::Vector3d(0.5, 0.0, 0.03)).norm(), 0.003);
  EXPECT_EQ(set.dropped_floaters, 5);
  for (int k = 0; k < set.points.target.cols(); ++k) {
    const int i = set.target_index[k];
    EXPECT_GT(map.target_logits(i), 0) << "only target Gaussians";
    EXPECT_GT(map.opacity_logits(i), 0) << "only opaque Gaussians";
    EXPECT_LT((set.points.target.col(k) + set.points.centre_world - map.means.row(i).transpose().cast<double>()).norm(), 1e-6)
        << "each point is its Gaussian's mean";
    EXPECT_LT(set.points.target.col(k).norm(), 0.031);
  }
  for (int k = 0; k < set.points.background.cols(); ++k) {
    EXPECT_LE(set.points.background.col(k).norm(), 0.12 + 1e-6);
    EXPECT_LT(map.target_logits(set.background_index[k]), 0);
  }
  // Farthest-point sampling spreads the background: it reaches out to the radius.
  EXPECT_GT(set.points.background.colwise().norm().maxCoeff(), 0.11);
}

TEST(MapPointSet, SameMapSamePointsAndSmallSetsAreKeptWhole) {
  const splat::GaussianMap map = synthetic_map();
  const Expected<MapPointSet> a = extract_map_points(map), b = extract_map_points(map);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->target_index, b->target_index);
  EXPECT_EQ(a->background_index, b->background_index);
  MapPointSettings few;
  few.voxel_m = 0;
  const splat::GaussianMap small = synthetic_map(200);
  const Expected<MapPointSet> c = extract_map_points(small, few);
  ASSERT_TRUE(c) << c.failure().reason;
  EXPECT_EQ(c->points.target.cols(), 200) << "fewer than 512 target Gaussians: all of them";
}

TEST(MapPointSet, BadMapsGiveTheReason) {
  auto reason = [](const splat::GaussianMap& map, const MapPointSettings& s = {}) {
    const Expected<MapPointSet> r = extract_map_points(map, s);
    EXPECT_FALSE(r);
    if (r) return std::string();
    EXPECT_EQ(r.failure().status, msg::STATUS_INVALID_ARGUMENT);
    return r.failure().reason;
  };
  splat::GaussianMap map = synthetic_map();
  map.target_logits.setConstant(-3.0f);
  EXPECT_NE(reason(map).find("no target Gaussians"), std::string::npos);

  MapPointSettings s;
  s.voxel_m = 0;
  EXPECT_NE(reason(synthetic_map(8), s).find("too little of the target"), std::string::npos);

  map = synthetic_map();
  map.means(7, 1) = std::nanf("");
  EXPECT_NE(reason(map).find("not usable"), std::string::npos);

  EXPECT_FALSE(extract_map_points(splat::GaussianMap{}));

  s = {};
  s.max_points = 0;
  EXPECT_THROW((void)extract_map_points(synthetic_map(), s), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::inference
