#pragma once
// Geometric collision checks of robot configurations and joint-space paths against a tabletop
// scene: the robot's URDF collision primitives (box, cylinder, sphere) against surface samples of
// the obstacles and against the table half-space. Forward kinematics through RobotModel (no Simbody
// here). Used by arm_sim to refuse arm moves that would hit objects or the table.
//
// What counts as a hit: an obstacle sample point closer than options.margin_m to a robot collision
// shape (exact point-to-primitive distance; points inside a shape count too), or the lowest point of
// a shape below table_z_m + table_margin_m. Obstacles are surfaces: a robot shape entirely inside an
// obstacle, away from all its samples, is not seen. Real contact is always seen when the obstacle's
// sample spacing is below the margin (every surface point has a sample within the spacing).
//
// Cost: one RobotModel::link_pose per checked link per configuration (the root and links on a fixed
// joint below an already posed link are composed instead), then rejects per (shape, obstacle) and
// per (shape, ~2 cm cluster of an obstacle's points) by bounding spheres and the exact distance of
// the sphere's centre, before point distances. Measured (Release, the shared 2-core dev machine,
// test_collision_check prints the figures), panda against 10 boxes/cylinders of ~3200 points each:
// 41-60 us per configuration with the arm clear (of which FK, 10 link_pose calls at 4-6 us each,
// is ~40-58 us), 46-66 us with the fingers 1.5 cm above the pile, 57-83 us 5 mm into it (a hit);
// a 41-configuration path 2.2-2.5 ms.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "agdds/robot/robot_model.hpp"
#include "agdds/robot/triangle_mesh.hpp"

namespace agdds::robot {

/// Surface sample points of one obstacle in the world (= robot root) frame, with a bounding sphere
/// for a quick reject.
struct Obstacle {
  int id = -1;                           ///< caller's id (arm_sim: scene object id); -1 is the table's
  std::vector<Eigen::Vector3d> points;   ///< surface samples, world frame
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius_m = 0;                   ///< all points within radius of centre

  /// Samples a closed triangle mesh given in its own frame and posed by world_T_mesh: every vertex
  /// plus area samples so that no point of the surface is farther than spacing_m from a sample
  /// (each triangle gets a barycentric grid whose cells have edges <= sqrt(3) * spacing_m; points
  /// shared by neighbouring triangles are kept once). Deterministic. Throws std::invalid_argument
  /// on an empty mesh, a bad triangle index or spacing_m <= 0.
  static Obstacle from_mesh(int id, const TriangleMesh& mesh, const Pose& world_T_mesh, double spacing_m = 0.005);
  /// Obstacle from world-frame points (e.g. a point cloud); centre and radius from the points
  /// (centre of their bounding box). Throws std::invalid_argument when a point is not finite.
  static Obstacle from_points(int id, std::vector<Eigen::Vector3d> points);
};

struct CollisionOptions {
  double margin_m = 0.01;          ///< clearance required between robot collision shapes and obstacles
  double table_z_m = 0.0;          ///< table top height (a half-space below); NaN = no table
  double table_margin_m = 0.005;
  /// Links allowed to touch the table. Empty = the root link only (the base stands on the table).
  std::vector<std::string> links_on_table;
  /// Path sampling: largest joint change between checked configurations (prismatic joints: metres,
  /// same number).
  double max_step_rad = 0.02;
};

struct CollisionReport {
  bool collides = false;
  std::string link;           ///< robot link that hits (the deepest hit at the first colliding configuration)
  int obstacle_id = -1;       ///< -1 = the table
  /// Along the whole waypoint path, 0..1 by joint-space (Euclidean) arc length, where it first hits;
  /// 0 for check() and single-waypoint paths.
  double path_fraction = 0;
  double penetration_m = 0;   ///< how far inside the inflated shape (margin included): margin - distance
  double margin_m = 0;        ///< the clearance that was violated (margin_m, or table_margin_m for the table)
  bool on_path = false;       ///< came from check_path with >= 2 waypoints (describe() then says where)
  Eigen::VectorXd q;          ///< the colliding configuration; empty when free
  Eigen::Vector3d point_world = Eigen::Vector3d::Zero();  ///< obstacle point hit / lowest shape point (table)
  int configurations_checked = 0;  ///< how many configurations were checked (up to and including the hit)

  /// e.g. "panda_link7 would come within 0.01 m of object 4 (0.0042 m too close) at 35 % of the path";
  /// "" when free.
  std::string describe() const;
};

/// Checks configurations of one robot against a fixed set of obstacles and the table. Holds a
/// reference to `model` (which must outlive it); like RobotModel not thread-safe: use one model and
/// checker per thread.
class CollisionChecker {
 public:
  /// Throws std::invalid_argument when an obstacle has a non-finite point or a point outside its
  /// bounding sphere, or an option is invalid (negative margin, max_step_rad <= 0), and
  /// std::out_of_range for an unknown link in options.links_on_table.
  CollisionChecker(const RobotModel& model, std::vector<Obstacle> obstacles, CollisionOptions options = {});
  ~CollisionChecker();
  CollisionChecker(CollisionChecker&&) noexcept;
  CollisionChecker& operator=(CollisionChecker&&) noexcept;

  /// Checks one configuration. `links`: link names to check (empty = every link with collision
  /// shapes; named links without shapes are ignored; unknown names throw std::out_of_range).
  /// Reports the deepest hit. Throws std::invalid_argument when q has the wrong size or non-finite entries.
  CollisionReport check(const Eigen::VectorXd& q, const std::vector<std::string>& links = {}) const;
  /// Checks the piecewise-linear joint path through waypoints (>= 1), sampled so that no joint
  /// moves more than options.max_step_rad between samples (waypoints included); stops at the first
  /// hit, reported at that sample (the path may touch up to one step earlier). Between samples a
  /// shape moves about max_step_rad x its distance from the moving joints (0.02 rad at 0.8 m: 1.6 cm);
  /// keep that below twice (margin + the shape's smallest half extent) or obstacle points can slip
  /// through between samples. Throws std::invalid_argument on no waypoints or a bad one.
  CollisionReport check_path(const std::vector<Eigen::VectorXd>& waypoints,
                             const std::vector<std::string>& links = {}) const;

  const std::vector<Obstacle>& obstacles() const;
  const CollisionOptions& options() const;

 private:
  struct Impl;
  const RobotModel* model_;
  std::vector<Obstacle> obstacles_;
  CollisionOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace agdds::robot
