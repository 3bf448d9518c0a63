#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include "agdds/robot/collision_check.hpp"
#include "agdds/robot/inverse_kinematics.hpp"

namespace agdds::robot {
namespace {

Eigen::Matrix3d rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

Pose translation(const Eigen::Vector3d& t) {
  Pose p = Pose::Identity();
  p.translation() = t;
  return p;
}

Eigen::VectorXd ready_q() {
  Eigen::VectorXd q(9);
  q << 0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.04, 0.04;
  return q;
}

// ---------------------------------------------------------------------------------------------
// Exact distances and margins on a robot with one box, one cylinder and one sphere far apart.

const char* kShapesUrdf = R"(<robot name="shapes">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <collision><origin xyz="0 0 0.5" rpy="0.3 -0.2 0.5"/><geometry><box size="0.1 0.2 0.3"/></geometry></collision>
  </link>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
    <collision><origin xyz="1 0 0.5" rpy="0.4 0.1 -0.7"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="tip">
    <inertial><mass value="0.5"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
    <collision><origin xyz="0 0.01 0" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <joint name="turn" type="revolute"><parent link="base"/><child link="arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="arm"/><child link="tip"/>
    <origin xyz="2 0 0.5" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
</robot>)";

class ShapesRobot : public ::testing::Test {
 protected:
  RobotModel model{parse_urdf_string(kShapesUrdf)};
  Eigen::VectorXd q = (Eigen::VectorXd(2) << 0.3, 0.1).finished();
  CollisionOptions opt = [] {
    CollisionOptions o;
    o.margin_m = 0.01;
    o.table_z_m = std::numeric_limits<double>::quiet_NaN();
    return o;
  }();

  Pose world_T_shape(const std::string& link) const {
    return model.link_pose(q, link) * model.description().links[model.description().link_index(link)].collisions[0].link_T_shape;
  }
  // Report for a single obstacle point given in the shape frame of `link`'s first collision.
  CollisionReport check_point(const std::string& link, const Eigen::Vector3d& p_shape) const {
    const CollisionChecker c(model, {Obstacle::from_points(7, {world_T_shape(link) * p_shape})}, opt);
    return c.check(q);
  }
  // Points at distance exactly d from each primitive (faces, edges, corners, caps, rims).
  static std::vector<Eigen::Vector3d> box_points(double d) {
    const Eigen::Vector3d h(0.05, 0.1, 0.15);
    return {Eigen::Vector3d(h.x() + d, 0.3 * h.y(), -0.2 * h.z()), Eigen::Vector3d(0.1 * h.x(), -h.y() - d, 0.5 * h.z()),
            Eigen::Vector3d(0, 0, -h.z() - d), Eigen::Vector3d(h.x() + d / std::sqrt(2.0), h.y() + d / std::sqrt(2.0), 0),
            h + Eigen::Vector3d::Constant(d / std::sqrt(3.0))};
  }
  static std::vector<Eigen::Vector3d> cylinder_points(double d) {
    const double r = 0.05, hl = 0.1;
    return {Eigen::Vector3d((r + d) * std::cos(0.7), (r + d) * std::sin(0.7), 0.3 * hl), Eigen::Vector3d(0.5 * r, -0.2 * r, hl + d),
            Eigen::Vector3d(0, 0, -hl - d), Eigen::Vector3d(-(r + d / std::sqrt(2.0)), 0, hl + d / std::sqrt(2.0))};
  }
  static std::vector<Eigen::Vector3d> sphere_points(double d) {
    return {Eigen::Vector3d(0.04 + d, 0, 0), (0.04 + d) * Eigen::Vector3d(1, -2, 0.5).normalized(), Eigen::Vector3d(0, 0, -0.04 - d)};
  }
};

TEST_F(ShapesRobot, GivenPointsAtEightTenthsOfTheMarginThenEachShapeHitsAndAtTwelveTenthsNot) {
  const double m = opt.margin_m;
  struct Case {
    std::string link;
    std::vector<Eigen::Vector3d> (*points)(double);
  };
  for (const Case& c : {Case{"base", &box_points}, Case{"arm", &cylinder_points}, Case{"tip", &sphere_points}}) {
    for (const Eigen::Vector3d& p : c.points(0.8 * m)) {
      const CollisionReport r = check_point(c.link, p);
      EXPECT_TRUE(r.collides) << c.link << " point " << p.transpose();
      EXPECT_EQ(r.link, c.link);
      EXPECT_EQ(r.obstacle_id, 7);
      EXPECT_NEAR(r.penetration_m, 0.2 * m, 1e-9) << c.link << " point " << p.transpose();
      EXPECT_DOUBLE_EQ(r.margin_m, m);
    }
    for (const Eigen::Vector3d& p : c.points(1.2 * m)) EXPECT_FALSE(check_point(c.link, p).collides) << c.link << " " << p.transpose();
    // Inside counts too: the shape centre is margin + its inner depth deep.
    const CollisionReport inside = check_point(c.link, Eigen::Vector3d::Zero());
    EXPECT_TRUE(inside.collides) << c.link;
    EXPECT_GT(inside.penetration_m, m);
  }
}

TEST_F(ShapesRobot, GivenAPrismaticPathThenItIsSampledInMetresLikeRadians) {
  // A point on the sphere's way: the tip slides from x 0.1 to 0.3 along the arm's x.
  Eigen::VectorXd a = q, b = q;
  a[1] = 0.1;
  b[1] = 0.3;
  const Eigen::Vector3d mid = model.link_pose((Eigen::VectorXd(2) << q[0], 0.2).finished(), "tip") * Eigen::Vector3d(0, 0.01, 0.045);
  const CollisionChecker c(model, {Obstacle::from_points(3, {mid})}, opt);
  EXPECT_FALSE(c.check(a).collides);
  EXPECT_FALSE(c.check(b).collides);
  const CollisionReport r = c.check_path({a, b});
  ASSERT_TRUE(r.collides);
  EXPECT_EQ(r.link, "tip");
  EXPECT_NEAR(r.path_fraction, 0.5, 0.1);
  const CollisionChecker free(model, {}, opt);
  EXPECT_EQ(free.check_path({a, b}).configurations_checked, 11);  // 0.2 m in 0.02 m steps, both ends
}

// ---------------------------------------------------------------------------------------------
// The panda-like arm.

class ArmCollision : public ::testing::Test {
 protected:
  RobotModel model = RobotModel::from_urdf_file(AGDDS_ARM_URDF);
  Eigen::VectorXd q = ready_q();
  Pose hand = model.link_pose(q, "panda_hand");  // approach axis z, closing axis x

  // A sphere of radius r centred on the hand's approach axis at hand-frame depth z.
  Obstacle sphere_on_axis(int id, double r, double z) const {
    return Obstacle::from_mesh(id, make_sphere_mesh(r, 24, 12), hand * translation(Eigen::Vector3d(0, 0, z)), 0.003);
  }
};

TEST_F(ArmCollision, GivenTheReadyConfigurationThenTheTableAndAnEmptySceneAreFree) {
  const CollisionChecker c(model, {});
  const CollisionReport r = c.check(q);
  EXPECT_FALSE(r.collides) << r.describe();
  EXPECT_EQ(r.describe(), "");
  EXPECT_EQ(r.q.size(), 0);
}

// Palm box: hand z 0.0064..0.0584; finger pads: z 0.0584..0.1124 at |x| 0.04..0.052 (open).
TEST_F(ArmCollision, GivenASphereUnderThePalmThenTheHandHitsItAndFiveCentimetresFurtherNot) {
  const double palm_bottom = 0.0324 + 0.026, r = 0.02, gap = 0.005;
  const CollisionChecker near(model, {sphere_on_axis(4, r, palm_bottom + r + gap)});
  const CollisionReport hit = near.check(q);
  ASSERT_TRUE(hit.collides);
  EXPECT_EQ(hit.link, "panda_hand");
  EXPECT_EQ(hit.obstacle_id, 4);
  EXPECT_NEAR(hit.penetration_m, 0.01 - gap, 0.0015);  // sphere mesh samples lie within 3 mm of the sphere
  EXPECT_EQ(hit.q, q);
  const CollisionChecker far(model, {sphere_on_axis(4, r, palm_bottom + r + gap + 0.05)});
  const CollisionReport miss = far.check(q);
  EXPECT_FALSE(miss.collides) << miss.describe();
}

TEST_F(ArmCollision, GivenABoxUnderTheFingerTipsThenAFingerHitsItAndFiveCentimetresFurtherNot) {
  const double tips = 0.1124, gap = 0.004;
  const TriangleMesh box = make_box_mesh(Eigen::Vector3d(0.12, 0.04, 0.04), 3);
  auto at = [&](double z) { return Obstacle::from_mesh(9, box, hand * translation(Eigen::Vector3d(0, 0, z)), 0.004); };
  const CollisionChecker near(model, {at(tips + gap + 0.02)});
  const CollisionReport hit = near.check(q);
  ASSERT_TRUE(hit.collides);
  EXPECT_TRUE(hit.link == "panda_leftfinger" || hit.link == "panda_rightfinger") << hit.link;
  EXPECT_EQ(hit.obstacle_id, 9);
  EXPECT_NEAR(hit.penetration_m, 0.01 - gap, 1e-6);  // a flat face against a flat pad: exact
  const CollisionChecker far(model, {at(tips + gap + 0.02 + 0.05)});
  EXPECT_FALSE(far.check(q).collides);
  // Only the named links are checked.
  EXPECT_FALSE(near.check(q, {"panda_link1", "panda_hand"}).collides);
  EXPECT_EQ(near.check(q, {"panda_rightfinger"}).link, "panda_rightfinger");
  EXPECT_FALSE(near.check(q, {"panda_tcp"}).collides);  // no shapes: nothing to check
  EXPECT_THROW(near.check(q, {"no_such_link"}), std::out_of_range);
}

// camera_link hangs on a fixed joint under panda_hand: its pose is composed from the hand's, which
// must agree with RobotModel's.
TEST_F(ArmCollision, GivenAPointBesideTheCameraThenTheCameraLinkHitsItWithinTheMarginOnly) {
  const Shape& cam = model.description().links[model.description().link_index("camera_link")].collisions.at(0);
  ASSERT_EQ(cam.kind, Shape::Kind::kBox);
  const Pose T = model.link_pose(q, "camera_link") * cam.link_T_shape;
  auto at = [&](double d) { return Obstacle::from_points(6, {T * Eigen::Vector3d(0.5 * cam.size_m.x() + d, 0.2 * cam.size_m.y(), 0)}); };
  const CollisionChecker near(model, {at(0.008)});
  const CollisionReport r = near.check(q);
  ASSERT_TRUE(r.collides);
  EXPECT_EQ(r.link, "camera_link");
  EXPECT_NEAR(r.penetration_m, 0.002, 1e-9);
  EXPECT_EQ(near.check(q, {"camera_link"}).penetration_m, r.penetration_m);
  EXPECT_FALSE(CollisionChecker(model, {at(0.012)}).check(q).collides);
}

TEST_F(ArmCollision, GivenTheHandPushedBelowTheTableThenItHitsTheTable) {
  Pose target = Pose::Identity();
  target.linear() = rx(M_PI);
  target.translation() = Eigen::Vector3d(0.5, 0.0, -0.02);
  IkOptions io;
  io.initial_q = q;
  const IkResult ik = solve_ik(model, "panda_tcp", target, io);
  ASSERT_TRUE(ik.reachable) << ik.reason;
  const CollisionChecker c(model, {});
  const CollisionReport r = c.check(ik.q);
  ASSERT_TRUE(r.collides);
  EXPECT_EQ(r.obstacle_id, -1);
  // The pads reach 9 mm beyond the tcp: 2.9 cm below the table plus the 5 mm table margin.
  EXPECT_TRUE(r.link == "panda_leftfinger" || r.link == "panda_rightfinger") << r.link;
  EXPECT_NEAR(r.penetration_m, 0.029 + 0.005, 1e-4);
  EXPECT_NEAR(r.point_world.z(), -0.029, 1e-4);
  EXPECT_NE(r.describe().find("the table"), std::string::npos) << r.describe();

  CollisionOptions no_table;
  no_table.table_z_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(CollisionChecker(model, {}, no_table).check(ik.q).collides);
}

TEST_F(ArmCollision, GivenTheDefaultOptionsThenTheBaseMayStandOnTheTableButNotOtherwise) {
  // panda_link0's cylinder reaches down to z = 0, inside the 5 mm table margin.
  EXPECT_FALSE(CollisionChecker(model, {}).check(q).collides);
  CollisionOptions o;
  o.links_on_table = {"panda_hand"};
  const CollisionReport r = CollisionChecker(model, {}, o).check(q);
  ASSERT_TRUE(r.collides);
  EXPECT_EQ(r.link, "panda_link0");
  EXPECT_EQ(r.obstacle_id, -1);
  EXPECT_NEAR(r.penetration_m, 0.005, 1e-9);
  o.links_on_table = {"no_such_link"};
  EXPECT_THROW(CollisionChecker(model, {}, o), std::out_of_range);
}

TEST_F(ArmCollision, GivenAPathPastAnObstacleThenItHitsPartWayAndAClearPathIsFree) {
  // Joint 1 swings the hand from one side of a sphere under the palm to the other.
  const Obstacle sphere = sphere_on_axis(5, 0.02, 0.0584 + 0.025);
  Eigen::VectorXd a = q, b = q;
  a[0] = -0.4;
  b[0] = 0.4;
  const CollisionChecker c(model, {sphere});
  ASSERT_FALSE(c.check(a).collides);
  ASSERT_FALSE(c.check(b).collides);
  const CollisionReport r = c.check_path({a, b});
  ASSERT_TRUE(r.collides);
  EXPECT_EQ(r.obstacle_id, 5);
  EXPECT_GT(r.path_fraction, 0.0);
  EXPECT_LT(r.path_fraction, 0.5);  // first hit on the way in
  EXPECT_GT(r.path_fraction, 0.2);
  EXPECT_TRUE(c.check(r.q).collides);
  EXPECT_NEAR(r.q[0], -0.4 + 0.8 * r.path_fraction, 1e-9);
  EXPECT_LT(r.configurations_checked, 41);
  std::cout << "[ path ] " << r.describe() << "\n";
  EXPECT_NE(r.describe().find("% of the path"), std::string::npos);

  // The same swing 30 cm above the sphere: free, every sample checked (0.8 rad in 0.02 rad steps).
  const CollisionChecker high(model, {Obstacle::from_mesh(5, make_sphere_mesh(0.02), hand * translation(Eigen::Vector3d(0, 0, -0.3)))});
  const CollisionReport clear = high.check_path({a, q, b});
  EXPECT_FALSE(clear.collides) << clear.describe();
  EXPECT_EQ(clear.configurations_checked, 41);

  // Path fractions are along the whole path: the hit on the second of two equal segments.
  Eigen::VectorXd far = a;
  far[0] = -1.2;
  const CollisionReport two = c.check_path({far, a, b});
  ASSERT_TRUE(two.collides);
  EXPECT_NEAR(two.path_fraction, 0.5 + 0.5 * r.path_fraction, 1e-9);
}

TEST_F(ArmCollision, GivenASingleWaypointThenThePathCheckEqualsTheConfigurationCheck) {
  const CollisionChecker c(model, {sphere_on_axis(2, 0.02, 0.0584 + 0.025)});
  Eigen::VectorXd free_q = q;
  free_q[0] = 0.5;
  for (const Eigen::VectorXd& x : {q, free_q}) {
    const CollisionReport a = c.check(x), b = c.check_path({x});
    EXPECT_EQ(a.collides, b.collides);
    EXPECT_EQ(a.link, b.link);
    EXPECT_EQ(a.obstacle_id, b.obstacle_id);
    EXPECT_EQ(a.path_fraction, b.path_fraction);
    EXPECT_EQ(a.penetration_m, b.penetration_m);
    EXPECT_EQ(a.on_path, b.on_path);
    EXPECT_EQ(a.q, b.q);
    EXPECT_EQ(a.describe(), b.describe());
    EXPECT_EQ(b.configurations_checked, 1);
  }
  EXPECT_TRUE(c.check(q).collides);
  EXPECT_EQ(c.check(q).path_fraction, 0.0);
  EXPECT_FALSE(c.check(free_q).collides);
}

TEST_F(ArmCollision, GivenAHitThenDescribeNamesTheLinkTheObjectAndWhere) {
  const CollisionChecker c(model, {sphere_on_axis(4, 0.02, 0.0584 + 0.025)});
  const CollisionReport one = c.check(q);
  ASSERT_TRUE(one.collides);
  const std::string d = one.describe();
  EXPECT_NE(d.find("panda_hand would come within 0.01 m of object 4"), std::string::npos) << d;
  EXPECT_NE(d.find("too close"), std::string::npos) << d;
  EXPECT_EQ(d.find("path"), std::string::npos) << d;
  CollisionReport on_path = one;
  on_path.on_path = true;
  on_path.path_fraction = 0.35;
  EXPECT_NE(on_path.describe().find("object 4 (") , std::string::npos);
  EXPECT_NE(on_path.describe().find("at 35 % of the path"), std::string::npos) << on_path.describe();
}

TEST_F(ArmCollision, GivenBadInputThenItThrows) {
  const CollisionChecker c(model, {});
  EXPECT_THROW(c.check(Eigen::VectorXd::Zero(7)), std::invalid_argument);
  Eigen::VectorXd nan_q = q;
  nan_q[3] = std::nan("");
  EXPECT_THROW(c.check(nan_q), std::invalid_argument);
  EXPECT_THROW(c.check_path({}), std::invalid_argument);
  EXPECT_THROW(c.check_path({q, Eigen::VectorXd::Zero(3)}), std::invalid_argument);
  Obstacle bad = Obstacle::from_points(1, {Eigen::Vector3d(0.5, 0, 0.1), Eigen::Vector3d(0.6, 0, 0.1)});
  bad.radius_m = 0.01;  // points outside the bounding sphere
  EXPECT_THROW(CollisionChecker(model, {bad}), std::invalid_argument);
  EXPECT_THROW(CollisionChecker(model, {Obstacle::from_points(-1, {Eigen::Vector3d(0.5, 0, 0.1)})}), std::invalid_argument);
  CollisionOptions o;
  o.max_step_rad = 0;
  EXPECT_THROW(CollisionChecker(model, {}, o), std::invalid_argument);
  EXPECT_THROW(Obstacle::from_mesh(1, make_box_mesh(Eigen::Vector3d::Constant(0.04)), Pose::Identity(), 0.0), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Obstacle sampling.

// Random area-uniform surface points of `mesh` posed by T must have a sample within `spacing`.
void expect_covered(const TriangleMesh& mesh, const Pose& T, double spacing, const Obstacle& o) {
  std::vector<double> cumulative;
  double area = 0;
  for (const auto& t : mesh.triangles) {
    area += 0.5 * (mesh.vertices[t[1]] - mesh.vertices[t[0]]).cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]).norm();
    cumulative.push_back(area);
  }
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double worst = 0;
  for (int k = 0; k < 2000; ++k) {
    const size_t tri = std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * area) - cumulative.begin();
    const auto& t = mesh.triangles[std::min(tri, mesh.triangles.size() - 1)];
    double a = u(rng), b = u(rng);
    if (a + b > 1) a = 1 - a, b = 1 - b;
    const Eigen::Vector3d& v0 = mesh.vertices[t[0]];
    const Eigen::Vector3d p = T * (v0 + a * (mesh.vertices[t[1]] - v0) + b * (mesh.vertices[t[2]] - v0));
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& s : o.points) nearest = std::min(nearest, (s - p).norm());
    worst = std::max(worst, nearest);
  }
  EXPECT_LE(worst, spacing);
  for (const auto& s : o.points) EXPECT_LE((s - o.centre).norm(), o.radius_m * (1 + 1e-12));
  for (const auto& v : mesh.vertices) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& s : o.points) nearest = std::min(nearest, (s - T * v).norm());
    EXPECT_LT(nearest, 1e-9);  // every vertex is a sample
  }
  std::cout << "[ from_mesh ] " << o.points.size() << " samples, worst random surface point " << worst * 1e3 << " mm from one (spacing "
            << spacing * 1e3 << " mm)\n";
}

TEST(ObstacleFromMesh, GivenAFourCentimetreBoxThenEverySurfacePointIsWithinTheSpacingOfASample) {
  const TriangleMesh box = make_box_mesh(Eigen::Vector3d::Constant(0.04));
  Pose T = translation(Eigen::Vector3d(0.5, -0.1, 0.02));
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const double spacing = 0.005;
  const Obstacle o = Obstacle::from_mesh(3, box, T, spacing);
  EXPECT_EQ(o.id, 3);
  EXPECT_TRUE(o.centre.isApprox(T.translation(), 1e-9));
  EXPECT_LE(o.radius_m, std::sqrt(3.0) * 0.02 + 1e-9);
  expect_covered(box, T, spacing, o);
  // Samples lie on the surface.
  for (const auto& s : o.points) {
    const Eigen::Vector3d p = T.inverse() * s;
    EXPECT_NEAR(p.cwiseAbs().maxCoeff(), 0.02, 1e-9);
  }
  // Deterministic.
  EXPECT_EQ(Obstacle::from_mesh(3, box, T, spacing).points, o.points);
}

TEST(ObstacleFromMesh, GivenCylinderAndSphereMeshesThenTheyAreCoveredToo) {
  const Pose T = translation(Eigen::Vector3d(0.4, 0.1, 0.05));
  expect_covered(make_cylinder_mesh(0.03, 0.1), T, 0.004, Obstacle::from_mesh(1, make_cylinder_mesh(0.03, 0.1), T, 0.004));
  expect_covered(make_sphere_mesh(0.025), T, 0.003, Obstacle::from_mesh(2, make_sphere_mesh(0.025), T, 0.003));
}

// ---------------------------------------------------------------------------------------------
// Cost on a 10-object scene (printed, not asserted: the machine is shared).

TEST_F(ArmCollision, GivenATenObjectSceneThenOneConfigurationChecksQuickly) {
  std::vector<Obstacle> scene;
  for (int i = 0; i < 10; ++i) {
    const Eigen::Vector3d centre(0.44 + 0.06 * (i % 3), -0.12 + 0.06 * (i / 3), 0.03);
    const TriangleMesh mesh = i % 2 == 0 ? make_box_mesh(Eigen::Vector3d(0.05, 0.04, 0.06), 2) : make_cylinder_mesh(0.025, 0.06, 24);
    scene.push_back(Obstacle::from_mesh(10 + i, mesh, translation(centre), 0.0025));
  }
  size_t points = 0;
  for (const auto& o : scene) points += o.points.size();
  const CollisionChecker c(model, scene);

  // Fingers 1.5 cm above the middle object's top (the pads reach 9 mm beyond the tcp).
  Pose above = Pose::Identity();
  above.linear() = rx(M_PI);
  above.translation() = Eigen::Vector3d(0.5, -0.06, 0.06 + 0.009 + 0.015);
  IkOptions io;
  io.initial_q = q;
  const IkResult ik = solve_ik(model, "panda_tcp", above, io);
  ASSERT_TRUE(ik.reachable) << ik.reason;
  Pose into = above;
  into.translation().z() -= 0.02;
  io.initial_q = ik.q;
  const IkResult ik_into = solve_ik(model, "panda_tcp", into, io);
  ASSERT_TRUE(ik_into.reachable) << ik_into.reason;

  auto time_us = [&](const Eigen::VectorXd& x, bool expect_hit) {
    EXPECT_EQ(c.check(x).collides, expect_hit) << c.check(x).describe();
    const int reps = 300;
    const auto t0 = std::chrono::steady_clock::now();
    int hits = 0;
    for (int k = 0; k < reps; ++k) hits += c.check(x).collides;
    const auto t1 = std::chrono::steady_clock::now();
    EXPECT_EQ(hits, expect_hit ? reps : 0);
    return std::chrono::duration<double, std::micro>(t1 - t0).count() / reps;
  };
  const double ready_us = time_us(q, false), above_us = time_us(ik.q, false), into_us = time_us(ik_into.q, true);
  const CollisionChecker fk_only(model, {}, [] {
    CollisionOptions o;
    o.table_z_m = std::numeric_limits<double>::quiet_NaN();
    return o;
  }());
  const int reps = 300;
  auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < reps; ++k) fk_only.check(q);
  const double fk_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;
  const int hand_link = model.description().link_index("panda_hand");
  t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < reps; ++k) model.link_pose(q, hand_link);
  const double one_fk_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() / reps;
  // A 0.8 rad swing of joint 1 with the fingers 1.5 cm above the pile: 41 configurations.
  Eigen::VectorXd a = ik.q, b = ik.q;
  a[0] -= 0.4;
  b[0] += 0.4;
  t0 = std::chrono::steady_clock::now();
  const CollisionReport swing = c.check_path({a, b});
  const double path_us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "[ timing ] 10 obstacles, " << points << " points (" << points / 10 << " each): ready " << ready_us
            << " us, fingers 1.5 cm above the pile " << above_us << " us, 5 mm into it (hit) " << into_us
            << " us per configuration; without obstacles and table (FK only, 10 link_pose calls) " << fk_us
            << " us; one link_pose " << one_fk_us << " us; a 0.8 rad joint-1 swing above the pile ("
            << swing.configurations_checked << " configurations, " << (swing.collides ? swing.describe() : "free") << ") "
            << path_us << " us\n";
}

}  // namespace
}  // namespace agdds::robot
