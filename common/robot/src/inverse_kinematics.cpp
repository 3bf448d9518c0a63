#include "agdds/robot/inverse_kinematics.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace agdds::robot {
namespace {

// Upper bound of the distance between the first moving joint of the chain and the link origin:
// the sum of the joint-to-joint offsets after that joint plus prismatic strokes.
double reach_bound_m(const RobotDescription& d, int link, Eigen::Vector3d* first_joint_in_root) {
  std::vector<int> path;  // joints from the root down to `link`
  for (int k = link; d.links[k].parent_joint >= 0; k = d.joints[d.links[k].parent_joint].parent_link)
    path.insert(path.begin(), d.links[k].parent_joint);
  Pose root_T_joint = Pose::Identity();
  double reach = 0.0;
  bool past_first_moving = false;
  for (int j : path) {
    const JointDescription& jd = d.joints[j];
    if (past_first_moving) {
      reach += jd.parent_T_joint.translation().norm();
    } else {
      root_T_joint = root_T_joint * jd.parent_T_joint;
      past_first_moving = jd.moves();
    }
    if (jd.type == JointType::kPrismatic) reach += std::max(std::abs(jd.lower), std::abs(jd.upper));
  }
  *first_joint_in_root = root_T_joint.translation();
  return reach;
}

Eigen::Matrix<double, 6, 1> pose_error(const Pose& current, const Pose& target, double w_rot) {
  Eigen::Matrix<double, 6, 1> e;
  e.head<3>() = target.translation() - current.translation();
  e.tail<3>() = w_rot * geometry::so3_log(target.linear() * current.linear().transpose());
  return e;
}

}  // namespace

IkResult solve_ik(const RobotModel& model, int link, const Pose& target, const IkOptions& o) {
  const Eigen::Matrix3d R = target.linear();
  if (!target.matrix().allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      R.determinant() < 0.0)
    throw std::invalid_argument("solve_ik: target is not a finite rigid transform");
  const int n = model.dof();
  Eigen::VectorXd q0 = o.initial_q.size() == 0 ? model.neutral_q() : o.initial_q;
  if (q0.size() != n || !q0.allFinite()) throw std::invalid_argument("solve_ik: initial_q has the wrong size or is not finite");
  const RobotDescription& d = model.description();
  if (link < 0 || link >= static_cast<int>(d.links.size())) throw std::out_of_range("solve_ik: bad link index");

  const Eigen::VectorXd lo = model.lower_limits(), hi = model.upper_limits();
  q0 = q0.cwiseMax(lo).cwiseMin(hi);
  const std::vector<int> chain = model.chain_q_indices(link);
  IkResult best;
  best.q = q0;
  best.position_error_m = std::numeric_limits<double>::infinity();
  best.rotation_error_rad = std::numeric_limits<double>::infinity();
  if (chain.empty()) {
    best.reason = "link '" + d.links[link].name + "' is not moved by any joint";
    return best;
  }
  Eigen::Vector3d first_joint;
  const double reach = reach_bound_m(d, link, &first_joint);
  const double dist = (target.translation() - first_joint).norm();
  if (dist > reach) {
    std::ostringstream s;
    s << "target is " << dist << " m from the first joint, beyond the chain's reach bound of " << reach << " m";
    best.reason = s.str();
    const Pose p = model.link_pose(q0, link);
    best.position_error_m = (p.translation() - target.translation()).norm();
    best.rotation_error_rad = geometry::rotation_distance_rad(p, target);
    return best;
  }

  std::mt19937 rng(o.rng_seed);
  const int m = static_cast<int>(chain.size());
  double best_cost = std::numeric_limits<double>::infinity();
  for (int s = 0; s <= o.random_seeds; ++s) {
    Eigen::VectorXd q = q0;
    if (s > 0) {
      for (int c : chain) {
        // Continuous joints have infinite limits: sample them over one turn.
        const double a = std::isfinite(lo[c]) ? lo[c] : -M_PI, b = std::isfinite(hi[c]) ? hi[c] : M_PI;
        q[c] = std::uniform_real_distribution<double>(a, b)(rng);
      }
    }
    ++best.seeds_tried;
    for (int it = 0; it < o.max_iterations; ++it) {
      const Pose p = model.link_pose(q, link);
      Eigen::Matrix<double, 6, 1> e = pose_error(p, target, o.rotation_weight);
      const double pe = e.head<3>().norm();
      const double re = o.rotation_weight > 0 ? e.tail<3>().norm() / o.rotation_weight : 0.0;
      // Best-so-far ranks 1 mm of position like 0.01 rad of rotation.
      const double cost = pe + 0.1 * re;
      if (cost < best_cost) {
        best_cost = cost;
        best.q = q;
        best.position_error_m = pe;
        best.rotation_error_rad = geometry::rotation_distance_rad(p, target);
      }
      if (pe < o.position_tolerance_m && (o.rotation_weight == 0 || re < o.rotation_tolerance_rad)) {
        best.q = q;
        best.position_error_m = pe;
        best.rotation_error_rad = geometry::rotation_distance_rad(p, target);
        best.reachable = true;
        return best;
      }
      const Eigen::MatrixXd Jfull = model.link_jacobian(q, link);
      Eigen::MatrixXd J(6, m);
      for (int k = 0; k < m; ++k) {
        J.col(k) = Jfull.col(chain[k]);
        J.col(k).tail<3>() *= o.rotation_weight;
      }
      // Clamping after the step keeps every iterate within limits (projected DLS).
      const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + o.damping * o.damping * Eigen::Matrix<double, 6, 6>::Identity();
      Eigen::VectorXd dq = J.transpose() * A.ldlt().solve(e);
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > o.max_step_rad) dq *= o.max_step_rad / largest;
      for (int k = 0; k < m; ++k) q[chain[k]] = std::min(hi[chain[k]], std::max(lo[chain[k]], q[chain[k]] + dq[k]));
    }
  }
  std::ostringstream s;
  s << "no configuration within joint limits reached the pose from " << best.seeds_tried
    << " seeds (best: position error " << best.position_error_m << " m, rotation error " << best.rotation_error_rad
    << " rad)";
  best.reason = s.str();
  return best;
}

IkResult solve_ik(const RobotModel& model, const std::string& link, const Pose& target, const IkOptions& o) {
  return solve_ik(model, model.description().link_index(link), target, o);
}

}  // namespace agdds::robot
