#include "agdds/robot/camera_reach.hpp"

#include <cmath>
#include <stdexcept>

namespace agdds::robot {

Eigen::VectorXd panda_ready_q(const RobotModel& model) {
  Eigen::VectorXd q = model.neutral_q();
  const double ready[7] = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
  for (int j = 0; j < 7; ++j) {
    try {
      q(model.q_index("panda_joint" + std::to_string(j + 1))) = ready[j];
    } catch (const std::out_of_range&) {
      // Another arm: keep its neutral configuration for this joint.
    }
  }
  return q;
}

CameraReach::CameraReach(const std::string& urdf_path, CameraReachSettings settings)
    : settings_(std::move(settings)),
      model_(std::make_unique<RobotModel>(RobotModel::from_urdf_file(urdf_path))) {
  if (!std::isfinite(settings_.table_z_m)) throw std::invalid_argument("CameraReach: table_z_m is not finite");
  if (!(settings_.max_reach_m > 0)) throw std::invalid_argument("CameraReach: max_reach_m must be > 0");
  camera_link_ = model_->description().link_index(settings_.camera_link);
  seed_q_ = settings_.ik.initial_q.size() > 0 ? settings_.ik.initial_q : panda_ready_q(*model_);
  if (seed_q_.size() != model_->dof()) throw std::invalid_argument("CameraReach: ik.initial_q has the wrong size");
  set_table_z(settings_.table_z_m);
}

CameraReach::~CameraReach() = default;
CameraReach::CameraReach(CameraReach&&) noexcept = default;
CameraReach& CameraReach::operator=(CameraReach&&) noexcept = default;

void CameraReach::set_table_z(double table_z_m) {
  if (!std::isfinite(table_z_m)) throw std::invalid_argument("CameraReach: table_z_m is not finite");
  if (table_check_ && settings_.table_z_m == table_z_m) return;
  settings_.table_z_m = table_z_m;
  CollisionOptions o;
  o.table_z_m = table_z_m;
  o.table_margin_m = settings_.table_margin_m;
  table_check_ = std::make_unique<CollisionChecker>(*model_, std::vector<Obstacle>{}, o);
}

std::string CameraReach::workspace_reason(const Pose& world_T_camera) const {
  const Eigen::Vector3d p = world_T_camera.translation();
  // The same test and text as arm_sim's refusal always had (reason() refuses NaN before this).
  if (p.norm() > settings_.max_reach_m || p.z() < settings_.table_z_m)
    return "camera position (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) +
           ") is outside the workspace (within " + std::to_string(settings_.max_reach_m) +
           " m of the base, above the table)";
  return "";
}

IkResult CameraReach::solve(const Pose& world_T_camera, const Eigen::VectorXd& initial_q) const {
  IkOptions o = settings_.ik;
  o.initial_q = initial_q.size() > 0 ? initial_q : seed_q_;
  return solve_ik(*model_, camera_link_, world_T_camera, o);
}

std::string CameraReach::reason(const Pose& world_T_camera) const {
  if (!world_T_camera.matrix().allFinite()) return "the pose is not a rigid transform";
  if (!workspace_reason(world_T_camera).empty()) return kOutsideWorkspace;
  IkResult r;
  try {
    r = solve(world_T_camera);
  } catch (const std::invalid_argument&) {
    return "the pose is not a rigid transform";
  }
  if (!r.reachable) return kNoIkSolution;
  if (settings_.check_table && table_check_->check(r.q).collides) return kHitsTable;
  return "";
}

}  // namespace agdds::robot
