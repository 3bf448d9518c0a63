#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>

#include "agdds/splat/splat_renderer.hpp"
#include "agdds/view_selection/view_selector.hpp"
#include "agdds/views/candidate_views.hpp"
#include "synthetic_scene.hpp"

namespace agdds::view_selection {
namespace {

SelectorSettings with_threads(int thread_count) {
  SelectorSettings s;
  s.thread_count = thread_count;
  return s;
}

// Two clusters 0.6 m apart; views_of_a / views_of_b look straight down at one cluster each from
// 0.4 m with a 40 degree field of view, so each sees only its own cluster.
const Eigen::Vector3d kA(0.0, 0.3, 0.0), kB(0.0, -0.3, 0.0);
constexpr int kPerCluster = 150;

camera::PinholeCamera narrow_camera() { return camera::PinholeCamera::from_horizontal_fov(64, 48, 40.0 * M_PI / 180); }
geometry::Pose view_of(const Eigen::Vector3d& c) { return views::sphere_view(c, 0.4, 0.0, 0.0); }

struct TwoClusters {
  splat::GaussianMap map = testing::two_cluster_map(kA, kB, kPerCluster);
  splat::FisherDiagonal h_d;
  MeanRows j;

  TwoClusters() {
    h_d.set_zero(map.size());
    j = MeanRows::Constant(map.size(), 3, 1.0);
  }
  /// H_D of a captured view of cluster a.
  void observe_a() {
    splat::SplatRenderer r(splat::RenderSettings{1});
    r.fisher_means(map, narrow_camera(), view_of(kA), {}, h_d);
  }
  SelectionInput input(Method m) const {
    SelectionInput in;
    in.method = m;
    in.target_centre = 0.5 * (kA + kB);
    in.camera = narrow_camera();
    in.map = &map;
    in.h_d = &h_d;
    in.entropy_gradient = &j;
    return in;
  }
};

TEST(ViewSelector, ClustersAreSeenOnlyByTheirOwnView) {
  TwoClusters s;
  splat::SplatRenderer r(splat::RenderSettings{1});
  splat::FisherDiagonal h;
  r.fisher_means(s.map, narrow_camera(), view_of(kA), {}, h);
  EXPECT_GT(h.means.topRows(kPerCluster).sum(), 0.0);
  EXPECT_EQ(h.means.bottomRows(kPerCluster).sum(), 0.0);
}

TEST(ViewSelector, ActivegraspPrefersTheViewOfLargeGradient) {
  TwoClusters s;
  ViewSelector selector;
  for (int large : {0, 1}) {
    s.j.topRows(kPerCluster).setConstant(large == 0 ? 1.0 : 0.01);
    s.j.bottomRows(kPerCluster).setConstant(large == 1 ? 1.0 : 0.01);
    const SelectionResult r = selector.select_among(s.input(Method::activegrasp), {view_of(kA), view_of(kB)});
    ASSERT_TRUE(r.ok()) << r.failure;
    ASSERT_TRUE(r.view_chosen);
    EXPECT_EQ(r.chosen_index, large);
    EXPECT_GT(r.candidates[large].score, 100 * r.candidates[1 - large].score);
  }
}

TEST(ViewSelector, ActivegraspPrefersTheViewOfSmallHd) {
  TwoClusters s;
  s.observe_a();
  ViewSelector selector;
  const SelectionResult r = selector.select_among(s.input(Method::activegrasp), {view_of(kA), view_of(kB)});
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_EQ(r.chosen_index, 1) << "cluster a is observed already";
  EXPECT_GT(r.candidates[1].score, r.candidates[0].score);
  // With J large on the observed cluster only, the view of b has nothing to offer.
  s.j.bottomRows(kPerCluster).setZero();
  const SelectionResult only_a = selector.select_among(s.input(Method::activegrasp), {view_of(kA), view_of(kB)});
  EXPECT_EQ(only_a.chosen_index, 0);
  EXPECT_EQ(only_a.candidates[1].score, 0.0);
}

TEST(ViewSelector, FisherrfPrefersTheViewOfUnobservedGaussians) {
  TwoClusters s;
  s.observe_a();
  ViewSelector selector;
  const SelectionResult r = selector.select_among(s.input(Method::fisherrf), {view_of(kA), view_of(kB)});
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_EQ(r.chosen_index, 1);
  EXPECT_GT(r.candidates[1].score, 10 * r.candidates[0].score);
}

TEST(ViewSelector, ScoresEqualTheDirectFormula) {
  TwoClusters s;
  s.observe_a();
  std::mt19937 rng(5);
  std::normal_distribution<double> n01;
  for (int i = 0; i < s.j.rows(); ++i)
    for (int k = 0; k < 3; ++k) s.j(i, k) = n01(rng);
  // H_D of a slightly different view of a, so H_D and H_v differ where both are non-zero.
  const geometry::Pose candidate = views::sphere_view(kA, 0.35, 0.3, 1.0);
  splat::SplatRenderer r(splat::RenderSettings{1});
  splat::FisherDiagonal h_v;
  r.fisher_means(s.map, narrow_camera(), candidate, {}, h_v);
  ASSERT_GT(h_v.means.sum(), 0.0);
  for (double lambda : {1e-4, 1e-1}) {
    long double ig = 0.0L, frf = 0.0L;
    for (int i = 0; i < s.j.rows(); ++i)
      for (int k = 0; k < 3; ++k) {
        const long double hd = s.h_d.means(i, k), hv = h_v.means(i, k), j = s.j(i, k);
        ig += 0.5L * j * j * (1.0L / (hd + lambda) - 1.0L / (hd + hv + lambda));
        frf += hv / (hd + lambda);
      }
    ViewSelector selector;
    SelectionInput in = s.input(Method::activegrasp);
    in.lambda = lambda;
    const SelectionResult a = selector.select_among(in, {candidate});
    in.method = Method::fisherrf;
    const SelectionResult f = selector.select_among(in, {candidate});
    ASSERT_TRUE(a.ok() && f.ok());
    EXPECT_NEAR(a.chosen_score, static_cast<double>(ig), 1e-10 * static_cast<double>(ig));
    EXPECT_NEAR(f.chosen_score, static_cast<double>(frf), 1e-12 * static_cast<double>(frf));
    EXPECT_NEAR(activegrasp_score(s.j, s.h_d.means, h_v.means, lambda), static_cast<double>(ig),
                1e-10 * static_cast<double>(ig));
  }
}

TEST(ViewSelector, ActivegraspCropEqualsTheFullImage) {
  // Cluster a carries J; cluster b and 40 wide Gaussians around a (3-6 cm, some far off-axis in
  // most candidates) only occlude.
  splat::GaussianMap map = testing::two_cluster_map(kA, kB, kPerCluster);
  const int base = map.size(), wide = 40;
  splat::GaussianMap grown;
  grown.resize(base + wide);
  grown.means.topRows(base) = map.means;
  grown.log_scales.head(base) = map.log_scales;
  grown.opacity_logits.head(base) = map.opacity_logits;
  grown.colors.topRows(base) = map.colors;
  grown.target_logits.head(base) = map.target_logits;
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = base; i < base + wide; ++i) {
    grown.means.row(i) = (kA + Eigen::Vector3d(0.2 * u(rng), 0.2 * u(rng), 0.05 + 0.1 * u(rng))).cast<float>().transpose();
    grown.log_scales[i] = static_cast<float>(std::log(0.045 + 0.015 * u(rng)));
    grown.opacity_logits[i] = static_cast<float>(u(rng));
    grown.colors.row(i).setZero();
    grown.target_logits[i] = 0.0f;
  }
  splat::FisherDiagonal h_d;
  splat::SplatRenderer r(splat::RenderSettings{1});
  r.fisher_means(grown, narrow_camera(), view_of(kA), {}, h_d);
  MeanRows j = MeanRows::Zero(grown.size(), 3);
  std::normal_distribution<double> n01;
  for (int i = 0; i < kPerCluster; ++i)
    for (int k = 0; k < 3; ++k) j(i, k) = n01(rng);

  SelectionInput in;
  in.method = Method::activegrasp;
  in.target_centre = kA;
  in.candidate_count = 64;
  in.seed = 5;
  in.camera = camera::PinholeCamera::from_horizontal_fov(160, 120, M_PI / 2);
  in.map = &grown;
  in.h_d = &h_d;
  in.entropy_gradient = &j;
  SelectorSettings full_settings;
  full_settings.crop_to_gradient_support = false;
  ViewSelector cropped, full(full_settings);
  const SelectionResult rc = cropped.select(in), rf = full.select(in);
  ASSERT_TRUE(rc.ok() && rf.ok()) << rc.failure << rf.failure;
  EXPECT_EQ(rc.chosen_index, rf.chosen_index);
  for (std::size_t i = 0; i < rf.candidates.size(); ++i) {
    EXPECT_GT(rf.candidates[i].score, 0.0) << i;
    EXPECT_NEAR(rc.candidates[i].score, rf.candidates[i].score, 1e-5 * rf.candidates[i].score) << "candidate " << i;
  }
  // Looking away from the support: 0 without rendering, as the full image gives.
  const geometry::Pose away = views::sphere_view(kB, 0.3, 0.0, 0.0);
  const SelectionResult zc = cropped.select_among(in, {away}), zf = full.select_among(in, {away});
  EXPECT_EQ(zc.candidates[0].score, 0.0);
  EXPECT_EQ(zf.candidates[0].score, 0.0);
}

// Breyer on a box on the table seen from +x only.
struct BoxScene {
  testing::BoxOnTable scene;
  std::vector<DepthView> taken;
  Eigen::Vector3d centre{0.5, 0.0, 0.03};
  BoxScene() {
    scene.box.min_m = centre - Eigen::Vector3d::Constant(0.03);
    scene.box.max_m = centre + Eigen::Vector3d::Constant(0.03);
    taken.push_back(scene.view(camera::PinholeCamera::from_horizontal_fov(80, 60, M_PI / 2),
                               views::sphere_view(centre, 0.4, M_PI / 3, 0.0)));
  }
  SelectionInput input() const {
    SelectionInput in;
    in.method = Method::breyer;
    in.target_centre = centre;
    in.camera = camera::PinholeCamera::from_horizontal_fov(160, 120, M_PI / 2);
    in.views_taken = &taken;
    in.target_box = scene.box;
    return in;
  }
};

TEST(ViewSelector, BreyerPrefersTheUnseenSide) {
  const BoxScene b;
  ViewSelector selector;
  const std::vector<geometry::Pose> poses = {views::sphere_view(b.centre, 0.4, M_PI / 3, 0.0),
                                             views::sphere_view(b.centre, 0.4, M_PI / 3, M_PI)};
  const SelectionResult r = selector.select_among(b.input(), poses);
  ASSERT_TRUE(r.ok()) << r.failure;
  EXPECT_EQ(r.chosen_index, 1);
  EXPECT_GT(r.candidates[1].score, 10 * r.candidates[0].score);
  EXPECT_EQ(r.candidates[1].score, std::floor(r.candidates[1].score)) << "a count of voxels";
  // Over sampled candidates the chosen one looks from the side the taken view did not see (-x).
  const SelectionResult sampled = selector.select(b.input());
  ASSERT_TRUE(sampled.ok()) << sampled.failure;
  EXPECT_LT(sampled.chosen_world_T_camera.translation().x(), b.centre.x());
}

TEST(ViewSelector, RandomIsSeeded) {
  ViewSelector selector;
  SelectionInput in;
  in.method = Method::random;
  in.target_centre = Eigen::Vector3d(0.5, 0, 0.05);
  in.camera = narrow_camera();
  in.seed = 11;
  const SelectionResult a = selector.select(in), b = selector.select(in);
  ASSERT_TRUE(a.ok()) << a.failure;
  ASSERT_EQ(a.candidates.size(), 192u);
  EXPECT_EQ(a.chosen_index, b.chosen_index);
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].score, b.candidates[i].score);
    EXPECT_GE(a.candidates[i].score, 0.0);
    EXPECT_LT(a.candidates[i].score, 1.0);
  }
  in.seed = 12;
  const SelectionResult c = selector.select(in);
  EXPECT_NE(a.candidates[0].score, c.candidates[0].score);
  EXPECT_FALSE(a.candidates[0].world_T_camera.isApprox(c.candidates[0].world_T_camera));
}

TEST(ViewSelector, CandidatesAreTheSharedDistribution) {
  ViewSelector selector;
  SelectionInput in;
  in.method = Method::random;
  in.target_centre = Eigen::Vector3d(0.5, 0, 0.05);
  in.camera = narrow_camera();
  in.seed = 4;
  in.candidate_count = 17;
  const SelectionResult r = selector.select(in);
  std::mt19937 rng(4);
  const std::vector<geometry::Pose> expected = views::sample_candidate_views(in.target_centre, 17, rng);
  ASSERT_EQ(r.candidates.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    EXPECT_TRUE(r.candidates[i].world_T_camera.isApprox(expected[i]));
}

TEST(ViewSelector, FixedChoosesNoView) {
  ViewSelector selector;
  SelectionInput in;
  in.method = Method::fixed;
  const SelectionResult r = selector.select(in);
  EXPECT_TRUE(r.ok()) << r.failure;
  EXPECT_FALSE(r.view_chosen);
  EXPECT_EQ(r.chosen_index, -1);
  EXPECT_TRUE(r.candidates.empty());
}

TEST(ViewSelector, ReachabilityFilterCountsReasons) {
  TwoClusters s;
  SelectionInput in = s.input(Method::fisherrf);
  in.seed = 9;
  in.candidate_count = 64;
  in.reachable = [](const geometry::Pose& T) -> std::string {
    if (T.translation().y() > 0.1) return "outside the workspace";
    if (T.translation().z() > 0.4) return "no IK solution";
    return {};
  };
  ViewSelector selector;
  const SelectionResult r = selector.select(in);
  ASSERT_TRUE(r.ok()) << r.failure;
  std::map<std::string, int> expected;
  int reachable = 0;
  for (const CandidateScore& c : r.candidates) {
    const std::string why = in.reachable(c.world_T_camera);
    EXPECT_EQ(c.unreachable_reason, why);
    EXPECT_EQ(c.reachable, why.empty());
    if (why.empty()) {
      ++reachable;
    } else {
      ++expected[why];
      EXPECT_EQ(c.score, 0.0);
    }
  }
  EXPECT_EQ(r.reachable_count, reachable);
  EXPECT_EQ(r.unreachable_reasons, expected);
  EXPECT_EQ(expected.size(), 2u);
  EXPECT_GT(reachable, 0);
  EXPECT_TRUE(r.candidates[r.chosen_index].reachable);

  in.reachable = [](const geometry::Pose&) -> std::string { throw std::runtime_error("planner down"); };
  const SelectionResult none = selector.select(in);
  EXPECT_FALSE(none.ok());
  EXPECT_NE(none.failure.find("no reachable candidate"), std::string::npos) << none.failure;
  EXPECT_EQ(none.unreachable_reasons.at("reachability check failed: planner down"), 64);
  EXPECT_FALSE(none.view_chosen);
}

TEST(ViewSelector, BadInputIsRefusedWithAReason) {
  TwoClusters s;
  ViewSelector selector;
  auto refusal = [&](const SelectionInput& in) {
    SelectionResult r;
    EXPECT_NO_THROW(r = selector.select(in));
    EXPECT_FALSE(r.view_chosen);
    return r.failure;
  };
  auto expect_reason = [&](const SelectionInput& in, const std::string& words) {
    const std::string why = refusal(in);
    EXPECT_NE(why.find(words), std::string::npos) << "reason: '" << why << "', expected '" << words << "'";
  };

  splat::FisherDiagonal short_h_d;
  short_h_d.set_zero(s.map.size() - 1);
  SelectionInput in = s.input(Method::fisherrf);
  in.h_d = &short_h_d;
  expect_reason(in, "H_D has 299 rows, the map 300 Gaussians");

  const MeanRows short_j = MeanRows::Zero(5, 3);
  in = s.input(Method::activegrasp);
  in.entropy_gradient = &short_j;
  expect_reason(in, "entropy gradient J has 5 rows");
  in.entropy_gradient = nullptr;
  expect_reason(in, "entropy gradient J is missing");

  in = s.input(Method::activegrasp);
  in.target_centre.x() = std::numeric_limits<double>::quiet_NaN();
  expect_reason(in, "target centre is not finite");

  in = s.input(Method::activegrasp);
  in.method = static_cast<Method>(42);
  expect_reason(in, "unknown method");
  EXPECT_FALSE(parse_method("nbv").has_value());
  EXPECT_EQ(parse_method("breyer"), Method::breyer);
  EXPECT_STREQ(method_name(Method::fisherrf), "fisherrf");

  in = s.input(Method::fisherrf);
  in.map = nullptr;
  expect_reason(in, "the map is missing");

  splat::FisherDiagonal negative = s.h_d;
  negative.means(3, 1) = -1.0;
  in = s.input(Method::fisherrf);
  in.h_d = &negative;
  expect_reason(in, "H_D has negative entries");

  MeanRows nan_j = s.j;
  nan_j(7, 2) = std::numeric_limits<double>::quiet_NaN();
  in = s.input(Method::activegrasp);
  in.entropy_gradient = &nan_j;
  expect_reason(in, "J has non-finite entries");

  in = s.input(Method::activegrasp);
  in.lambda = 0.0;
  expect_reason(in, "lambda must be > 0");

  in = s.input(Method::activegrasp);
  in.camera.width = 0;
  expect_reason(in, "camera:");

  in = s.input(Method::breyer);
  expect_reason(in, "breyer needs the target box");

  EXPECT_THROW(ViewSelector(with_threads(0)), std::invalid_argument);
}

TEST(ViewSelector, SparseEntropyGradientIsScattered) {
  MeanRows j;
  EXPECT_EQ(scatter_entropy_gradient(4, {3, 1}, {1, 2, 3, 4, 5, 6}, j), "");
  ASSERT_EQ(j.rows(), 4);
  EXPECT_EQ(j.row(3), Eigen::RowVector3d(1, 2, 3));
  EXPECT_EQ(j.row(1), Eigen::RowVector3d(4, 5, 6));
  EXPECT_EQ(j.row(0).squaredNorm() + j.row(2).squaredNorm(), 0.0);
  EXPECT_NE(scatter_entropy_gradient(4, {3}, {1, 2}, j).find("2 values for 1 indices"), std::string::npos);
  EXPECT_NE(scatter_entropy_gradient(4, {4}, {1, 2, 3}, j).find("index 4 is not below"), std::string::npos);
  EXPECT_NE(scatter_entropy_gradient(4, {2, 2}, {1, 2, 3, 1, 2, 3}, j).find("appears twice"), std::string::npos);
  EXPECT_NE(scatter_entropy_gradient(4, {0}, {1, std::nanf(""), 3}, j).find("not finite"), std::string::npos);
}

TEST(ViewSelector, SameResultOnOneAndTwoThreads) {
  TwoClusters s;
  s.observe_a();
  std::mt19937 rng(2);
  std::normal_distribution<double> n01;
  for (int i = 0; i < s.j.rows(); ++i)
    for (int k = 0; k < 3; ++k) s.j(i, k) = n01(rng);
  const BoxScene b;
  ViewSelector one(with_threads(1)), two(with_threads(2));
  for (Method m : {Method::activegrasp, Method::fisherrf, Method::breyer, Method::random}) {
    SelectionInput in = m == Method::breyer ? b.input() : s.input(m);
    in.candidate_count = 48;
    in.seed = 21;
    if (m != Method::breyer) in.target_centre = Eigen::Vector3d(0.0, 0.15, 0.0);
    const SelectionResult r1 = one.select(in), r2 = two.select(in);
    ASSERT_TRUE(r1.ok() && r2.ok()) << method_name(m) << ": " << r1.failure << r2.failure;
    EXPECT_EQ(r1.chosen_index, r2.chosen_index) << method_name(m);
    int non_zero = 0;
    for (std::size_t i = 0; i < r1.candidates.size(); ++i) {
      EXPECT_EQ(r1.candidates[i].score, r2.candidates[i].score) << method_name(m) << " candidate " << i;
      non_zero += r1.candidates[i].score != 0.0;
    }
    EXPECT_GT(non_zero, 10) << method_name(m);
  }
}

}  // namespace
}  // namespace agdds::view_selection
