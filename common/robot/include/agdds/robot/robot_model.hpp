#pragma once
// Kinematics of a URDF robot (forward kinematics and Jacobians of any link), computed by a Simbody
// model of the robot with its root welded at the origin. Simbody stays behind a pimpl so that
// users (view selection, planners) compile without its headers.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "agdds/robot/robot_description.hpp"

namespace agdds::robot {

class RobotModel {
 public:
  /// Builds the kinematic model. Throws std::invalid_argument/std::runtime_error on a robot that
  /// Simbody cannot represent (e.g. a massless link on a moving joint with no massive children).
  explicit RobotModel(RobotDescription description);
  static RobotModel from_urdf_file(const std::string& path);
  ~RobotModel();
  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;

  const RobotDescription& description() const;

  /// Number of moving joints; the size of every configuration vector q.
  int dof() const;
  /// Joint indices (into description().joints) in q order.
  const std::vector<int>& q_joints() const;
  /// Position of the named moving joint in q; throws std::out_of_range if it is not one.
  int q_index(const std::string& joint) const;
  Eigen::VectorXd lower_limits() const;  ///< -inf for continuous joints
  Eigen::VectorXd upper_limits() const;
  /// q with every joint at zero, clamped into its limits.
  Eigen::VectorXd neutral_q() const;
  /// True when every entry is finite and within limits (tolerance `tol`).
  bool within_limits(const Eigen::VectorXd& q, double tol = 1e-9) const;

  /// root_T_link at configuration q. Preconditions: q.size() == dof(), finite. Not thread-safe
  /// (one internal Simbody state); use one RobotModel per thread.
  Pose link_pose(const Eigen::VectorXd& q, int link) const;
  Pose link_pose(const Eigen::VectorXd& q, const std::string& link) const;
  /// Geometric Jacobian (6 x dof) of the link frame origin in root axes, rows (v, omega):
  /// translation first, matching geometry::se3_exp.
  Eigen::MatrixXd link_jacobian(const Eigen::VectorXd& q, int link) const;
  /// q positions of the joints between the root and `link` (those that move it).
  std::vector<int> chain_q_indices(int link) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace agdds::robot
