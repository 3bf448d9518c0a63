#include "agdds/robot/robot_model.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "agdds/robot/simbody_robot.hpp"

namespace agdds::robot {

struct RobotModel::Impl {
  RobotDescription d;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  SimbodyRobot built;
  std::vector<int> q_joints;      // joint index per q
  std::vector<int> simbody_q;     // Simbody QIndex per q
  std::vector<int> q_of_joint;    // q per joint, -1 for fixed
  mutable SimTK::State state;

  void set_q(const Eigen::VectorXd& q) const {
    if (q.size() != static_cast<int>(q_joints.size()))
      throw std::invalid_argument("RobotModel: q has " + std::to_string(q.size()) + " entries, robot has " +
                                  std::to_string(q_joints.size()) + " moving joints");
    if (!q.allFinite()) throw std::invalid_argument("RobotModel: q has non-finite entries");
    for (int i = 0; i < q.size(); ++i) state.updQ()[simbody_q[i]] = q[i];
    system.realize(state, SimTK::Stage::Position);
  }
  void check_link(int link) const {
    if (link < 0 || link >= static_cast<int>(d.links.size())) throw std::out_of_range("RobotModel: bad link index");
  }
};

RobotModel::RobotModel(RobotDescription description) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.d = std::move(description);
  SimbodyRobotOptions opt;
  opt.add_joint_limits = false;  // kinematics only
  opt.add_joint_damping = false;
  m.built = add_robot_to_system(m.d, m.matter, m.forces, opt);
  m.state = m.system.realizeTopology();
  m.system.realizeModel(m.state);
  m.q_of_joint.assign(m.d.joints.size(), -1);
  for (size_t j = 0; j < m.d.joints.size(); ++j) {
    if (!m.d.joints[j].moves()) continue;
    m.q_of_joint[j] = static_cast<int>(m.q_joints.size());
    m.q_joints.push_back(static_cast<int>(j));
    m.simbody_q.push_back(m.matter.getMobilizedBody(m.built.joint_body[j]).getFirstQIndex(m.state));
  }
}

RobotModel RobotModel::from_urdf_file(const std::string& path) { return RobotModel(parse_urdf_file(path)); }
RobotModel::~RobotModel() = default;
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;

const RobotDescription& RobotModel::description() const { return impl_->d; }
int RobotModel::dof() const { return static_cast<int>(impl_->q_joints.size()); }
const std::vector<int>& RobotModel::q_joints() const { return impl_->q_joints; }

int RobotModel::q_index(const std::string& joint) const {
  const int q = impl_->q_of_joint.at(impl_->d.joint_index(joint));
  if (q < 0) throw std::out_of_range("RobotModel: joint '" + joint + "' is fixed");
  return q;
}

Eigen::VectorXd RobotModel::lower_limits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = impl_->d.joints[impl_->q_joints[i]].lower;
  return v;
}

Eigen::VectorXd RobotModel::upper_limits() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = impl_->d.joints[impl_->q_joints[i]].upper;
  return v;
}

Eigen::VectorXd RobotModel::neutral_q() const {
  return Eigen::VectorXd::Zero(dof()).cwiseMax(lower_limits()).cwiseMin(upper_limits());
}

bool RobotModel::within_limits(const Eigen::VectorXd& q, double tol) const {
  if (q.size() != dof() || !q.allFinite()) return false;
  return ((q - lower_limits()).array() >= -tol).all() && ((upper_limits() - q).array() >= -tol).all();
}

Pose RobotModel::link_pose(const Eigen::VectorXd& q, int link) const {
  impl_->check_link(link);
  impl_->set_q(q);
  return from_simtk(impl_->matter.getMobilizedBody(impl_->built.link_body[link]).getBodyTransform(impl_->state));
}

Pose RobotModel::link_pose(const Eigen::VectorXd& q, const std::string& link) const {
  return link_pose(q, impl_->d.link_index(link));
}

Eigen::MatrixXd RobotModel::link_jacobian(const Eigen::VectorXd& q, int link) const {
  impl_->check_link(link);
  impl_->set_q(q);
  SimTK::Matrix J;  // 6 x nu, rows (omega, v) in Ground
  impl_->matter.calcFrameJacobian(impl_->state, impl_->built.link_body[link], SimTK::Vec3(0), J);
  Eigen::MatrixXd out(6, dof());
  for (int i = 0; i < dof(); ++i) {
    // Pin and Slider have one q and one u each, so the u index equals the q index here.
    const int u = impl_->simbody_q[i];
    for (int r = 0; r < 3; ++r) {
      out(r, i) = J(3 + r, u);
      out(3 + r, i) = J(r, u);
    }
  }
  return out;
}

std::vector<int> RobotModel::chain_q_indices(int link) const {
  impl_->check_link(link);
  std::vector<int> out;
  for (int l = link; impl_->d.links[l].parent_joint >= 0;) {
    const int j = impl_->d.links[l].parent_joint;
    if (impl_->q_of_joint[j] >= 0) out.insert(out.begin(), impl_->q_of_joint[j]);
    l = impl_->d.joints[j].parent_link;
  }
  return out;
}

}  // namespace agdds::robot
