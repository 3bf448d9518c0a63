#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>

#include "agdds/robot/triangle_mesh.hpp"

namespace agdds::robot {
namespace {

// Every undirected edge of a closed mesh is used by exactly two triangles, once in each direction.
bool is_closed_and_consistent(const TriangleMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  for (const auto& [e, n] : directed) {
    if (n != 1) return false;
    const auto back = directed.find({e.second, e.first});
    if (back == directed.end() || back->second != 1) return false;
  }
  return true;
}

TEST(TriangleMesh, GivenPrimitivesThenTheyAreClosedWithOutwardWindingAndTheRightVolume) {
  const TriangleMesh box = make_box_mesh({0.02, 0.03, 0.04}, 3);
  EXPECT_TRUE(is_closed_and_consistent(box));
  EXPECT_NEAR(box.signed_volume_m3(), 0.02 * 0.03 * 0.04, 1e-12);

  const TriangleMesh cyl = make_cylinder_mesh(0.03, 0.1, 64);
  EXPECT_TRUE(is_closed_and_consistent(cyl));
  EXPECT_NEAR(cyl.signed_volume_m3(), M_PI * 0.03 * 0.03 * 0.1, 0.01 * M_PI * 0.03 * 0.03 * 0.1);

  const TriangleMesh sph = make_sphere_mesh(0.05, 64, 32);
  EXPECT_TRUE(is_closed_and_consistent(sph));
  EXPECT_NEAR(sph.signed_volume_m3(), 4.0 / 3.0 * M_PI * std::pow(0.05, 3), 0.01 * 4.0 / 3.0 * M_PI * std::pow(0.05, 3));

  const TriangleMesh cap = make_capsule_mesh(0.02, 0.04, 64, 32);
  EXPECT_TRUE(is_closed_and_consistent(cap));
  const double v_cap = M_PI * 0.02 * 0.02 * 0.04 + 4.0 / 3.0 * M_PI * std::pow(0.02, 3);
  EXPECT_NEAR(cap.signed_volume_m3(), v_cap, 0.02 * v_cap);

  const auto [lo, hi] = make_ellipsoid_mesh({0.01, 0.02, 0.03}).bounds();
  EXPECT_NEAR(hi.z(), 0.03, 1e-12);
  EXPECT_NEAR(lo.z(), -0.03, 1e-12);
}

TEST(TriangleMesh, GivenAnOpenProfileThenItIsRejected) {
  EXPECT_THROW(make_lathe_mesh({{0.01, 0}, {0.01, 0.1}, {0, 0.1}}, 8), std::invalid_argument);
  EXPECT_THROW(make_box_mesh({0.0, 1, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::robot
