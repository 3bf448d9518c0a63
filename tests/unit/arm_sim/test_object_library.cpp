#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "agdds/arm_sim/object_library.hpp"

namespace agdds::arm_sim {
namespace {

TEST(ObjectLibrary, GivenEveryFamilyThenObjectsAreClosedGraspableSizedAndMassive) {
  std::mt19937 rng(3);
  for (int f = 0; f < kObjectFamilyCount; ++f) {
    for (int k = 0; k < 5; ++k) {
      const ObjectModel o = make_object(static_cast<ObjectFamily>(f), rng);
      SCOPED_TRACE(family_name(o.family));
      ASSERT_FALSE(o.parts.empty());
      for (const auto& p : o.parts) EXPECT_GT(p.signed_volume_m3(), 0.0);
      const auto [lo, hi] = o.render_mesh.bounds();
      const Eigen::Vector3d ext = hi - lo;
      // 2-7 cm across (the grasp width); bottles may be taller.
      EXPECT_GE(ext.head<2>().minCoeff(), 0.02 - 1e-9);
      EXPECT_LE(ext.head<2>().maxCoeff(), 0.075);
      EXPECT_LE(ext.z(), 0.11);
      EXPECT_NEAR(lo.z(), 0.0, 1e-9);  // resting plane
      EXPECT_GE(o.mass_kg, 0.02);
      EXPECT_LE(o.mass_kg, 0.4);
      EXPECT_GT(o.friction, 0.4);
      const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(o.inertia_com_kgm2).eigenvalues();
      EXPECT_GT(ev.minCoeff(), 0.0);
      EXPECT_TRUE((o.com_m.array() >= lo.array()).all() && (o.com_m.array() <= hi.array()).all());
    }
  }
}

TEST(ObjectLibrary, GivenASolidBoxThenMassPropertiesMatchTheFormula) {
  std::vector<robot::TriangleMesh> parts{robot::make_box_mesh({0.02, 0.04, 0.06}, 2)};
  Eigen::Vector3d com;
  Eigen::Matrix3d I;
  compute_mass_properties(parts, 0.5, &com, &I);
  EXPECT_LT(com.norm(), 1e-12);
  EXPECT_NEAR(I(0, 0), 0.5 / 12 * (0.04 * 0.04 + 0.06 * 0.06), 1e-12);
  EXPECT_NEAR(I(2, 2), 0.5 / 12 * (0.02 * 0.02 + 0.04 * 0.04), 1e-12);
  EXPECT_NEAR(I(0, 1), 0.0, 1e-12);
}

}  // namespace
}  // namespace agdds::arm_sim
