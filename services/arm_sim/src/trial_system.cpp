#include "trial_system.hpp"

#include <algorithm>
#include <stdexcept>

#include "agdds/arm_sim/grasp_precheck.hpp"
#include "agdds/robot/triangle_mesh.hpp"
#include "contact_model.hpp"

namespace agdds::arm_sim {

// Position control of the floating hand (3 translations) and force-limited finger control. The
// setpoints live here, outside the State: safe because the integrator does not interpolate and the
// trial advances in 10 ms ticks (docs/arm_sim.md, Simbody 3.7 facts).
class HandController : public SimTK::Force::Custom::Implementation {
 public:
  HandController(const SimTK::MobilizedBody& hand, const SimTK::MobilizedBody& f1, const SimTK::MobilizedBody& f2,
                 SimTK::Vec3 gravity_comp_F, double finger_force_n)
      : hand_(hand), f1_(f1), f2_(f2), gravity_comp_F_(gravity_comp_F), finger_force_n_(finger_force_n) {}

  SimTK::Vec3 hand_q_goal{0};
  /// The set point's velocity, fed forward: without it the hand lagged 5-8 mm behind the moving
  /// set point, and 8 of 44 single-object grasps ended differently from the arm's execution
  /// (which tracks its trajectory with feedforward); 1 of 44 with it (docs/arm_sim.md).
  SimTK::Vec3 hand_v_goal{0};
  double finger_q_goal = 0.04;

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    constexpr double kp = 3000.0, kd = 100.0;  // N/m, N s/m: ~10 Hz for the 0.8 kg hand
    for (int i = 0; i < 3; ++i) {
      const double f = kp * (hand_q_goal[i] - hand_.getOneQ(s, i)) + kd * (hand_v_goal[i] - hand_.getOneU(s, i)) + gravity_comp_F_[i];
      hand_.applyOneMobilityForce(s, SimTK::MobilizerUIndex(i), f, mobility_forces);
    }
    for (const SimTK::MobilizedBody* f : {&f1_, &f2_})
      f->applyOneMobilityForce(s, SimTK::MobilizerUIndex(0),
                               finger_force(finger_q_goal, f->getOneQ(s, 0), f->getOneU(s, 0), finger_force_n_), mobility_forces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::MobilizedBody& hand_;
  const SimTK::MobilizedBody& f1_;
  const SimTK::MobilizedBody& f2_;
  SimTK::Vec3 gravity_comp_F_;
  double finger_force_n_;
};

namespace {

struct Box {
  Eigen::Vector3d lo, hi;
};

// Bounds of each collision shape of the hand subtree with each finger at finger_q, in the tcp frame.
std::vector<Box> hand_boxes_in_tcp(const robot::RobotDescription& robot, int hand, const Pose& hand_T_tcp, double finger_q) {
  std::vector<Box> boxes;
  const std::vector<Pose> hand_T_link = hand_link_poses(robot, hand, finger_q);
  for (int l : robot.subtree_links(hand)) {
    for (const auto& shape : robot.links[l].collisions) {
      Box b{Eigen::Vector3d::Constant(1e9), Eigen::Vector3d::Constant(-1e9)};
      for (const auto& v : robot::make_shape_mesh(shape).vertices) {
        const Eigen::Vector3d p = hand_T_tcp.inverse(Eigen::Isometry) * (hand_T_link[l] * (shape.link_T_shape * v));
        b.lo = b.lo.cwiseMin(p), b.hi = b.hi.cwiseMax(p);
      }
      boxes.push_back(b);
    }
  }
  return boxes;
}

double point_box_distance(const Eigen::Vector3d& p, const Box& b) {
  return (p - p.cwiseMax(b.lo).cwiseMin(b.hi)).norm();
}

enum class Role { kFree, kSupport, kOmitted };

// Which objects a trial simulates, and how (see GraspTrialOptions::clutter).
std::vector<Role> object_roles(const Scene& scene, const std::vector<Box>& hand_tcp, const Pose& world_T_tcp,
                               const GraspTrialOptions& o) {
  using Clutter = GraspTrialOptions::Clutter;
  std::vector<Role> roles(scene.objects.size(), o.clutter == Clutter::kAllFree ? Role::kFree : Role::kOmitted);
  if (o.clutter == Clutter::kAllFree) return roles;
  std::vector<Eigen::Vector3d> centre(scene.objects.size());
  size_t target = 0;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    centre[i] = scene.objects[i].world_T_object * scene.objects[i].model.bounds_centre_m;
    if (scene.objects[i].id == scene.target_id) target = i;
  }
  auto touches = [&](size_t i, size_t j, double margin) {
    return (centre[i] - centre[j]).norm() <
           scene.objects[i].model.bounding_radius_m + scene.objects[j].model.bounding_radius_m + margin;
  };
  // The hand's path: each shape's box stretched back along the approach axis to the pregrasp,
  // then the boxes at a few heights of the lift. Tested against the object's mesh vertices.
  std::vector<Box> approach = hand_tcp;
  for (Box& b : approach) b.lo.z() -= o.pregrasp_m;
  const Pose tcp_T_world = world_T_tcp.inverse(Eigen::Isometry);
  const Eigen::Vector3d up_tcp = tcp_T_world.linear() * Eigen::Vector3d::UnitZ();
  auto in_path = [&](size_t i) {
    const SceneObject& obj = scene.objects[i];
    if ((centre[i] - world_T_tcp.translation()).norm() > obj.model.bounding_radius_m + 0.3 + o.lift_m) return false;
    for (const auto& v : obj.model.render_mesh.vertices) {
      const Eigen::Vector3d p = tcp_T_world * (obj.world_T_object * v);
      for (const Box& b : approach)
        if (point_box_distance(p, b) < o.free_margin_m) return true;
      for (int k = 1; k <= 4; ++k)
        for (const Box& b : hand_tcp)  // the object seen from the lifted hand
          if (point_box_distance(p - 0.25 * k * o.lift_m * up_tcp, b) < o.free_margin_m) return true;
    }
    return false;
  };
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (i == target || (o.clutter == Clutter::kHandPath && in_path(i))) roles[i] = Role::kFree;
  // Objects resting on the target go up with it (or fall off): free too.
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (roles[i] != Role::kFree && centre[i].z() > centre[target].z() + 0.5 * scene.objects[target].model.bounding_radius_m &&
        touches(i, target, 0.0))
      roles[i] = Role::kFree;
  for (size_t j = 0; j < scene.objects.size(); ++j) {
    if (roles[j] != Role::kOmitted) continue;
    for (size_t i = 0; i < scene.objects.size(); ++i)
      if (roles[i] == Role::kFree && touches(i, j, o.support_margin_m)) {
        roles[j] = Role::kSupport;
        break;
      }
  }
  return roles;
}

}  // namespace

TrialSystem::TrialSystem(const Scene& scene, const robot::RobotDescription& robot, const GraspCandidate& grasp,
                         const GraspTrialOptions& o, const robot::RobotModel* arm, const ArmGraspPlan* plan)
    : scene_(scene), options_(o), arm_(arm), plan_(plan) {
  const Eigen::Matrix3d Rg = grasp.world_T_tcp.linear();
  if (!grasp.world_T_tcp.matrix().allFinite() || (Rg.transpose() * Rg - Eigen::Matrix3d::Identity()).norm() > 1e-6)
    throw std::invalid_argument("run_floating_grasp_trial: grasp pose is not a finite rigid transform");
  if ((arm == nullptr) != (plan == nullptr)) throw std::invalid_argument("TrialSystem: an arm needs its plan");
  (void)scene.object(scene.target_id);  // throws without a target
  const int hand = robot.link_index(o.hand_link), tcp = robot.link_index(o.tcp_link);
  const int j1 = robot.joint_index(o.finger_joints[0]), j2 = robot.joint_index(o.finger_joints[1]);
  // hand_T_tcp from the fixed joints between them.
  Pose hand_T_tcp = Pose::Identity();
  for (int l = tcp; l != hand; l = robot.joints[robot.links[l].parent_joint].parent_link) {
    if (robot.links[l].parent_joint < 0) throw std::invalid_argument("run_floating_grasp_trial: tcp is not below the hand");
    hand_T_tcp = robot.joints[robot.links[l].parent_joint].parent_T_joint * hand_T_tcp;
  }
  const Pose world_T_hand = grasp.world_T_tcp * hand_T_tcp.inverse(Eigen::Isometry);
  if (!(grasp.opening_m > 0) || !std::isfinite(grasp.opening_m))
    throw std::invalid_argument("run_floating_grasp_trial: the opening must be positive");
  finger_open_m_ = grasp.finger_q_m();
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].id == scene.target_id) target_index_ = i;

  // Friction transition velocity: a held object creeps at about this speed (docs/arm_sim.md).
  contact_.setTransitionVelocity(o.transition_velocity_mps);
  add_table_surface(matter_, scene.table);
  up_F_ = Rg.transpose() * Eigen::Vector3d::UnitZ();  // F has the hand's (= grasp's) axes
  const std::vector<Role> roles =
      object_roles(scene, hand_boxes_in_tcp(robot, hand, hand_T_tcp, finger_open_m_), grasp.world_T_tcp, o);
  bodies_.resize(scene.objects.size());
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (roles[i] == Role::kFree) {
      bodies_[i] = add_object_body(matter_, scene.objects[i].model);
      ++free_objects_;
    } else if (roles[i] == Role::kSupport) {
      add_fixed_object_surfaces(matter_, scene.objects[i]);
      ++support_objects_;
    }
  }

  robot::SimbodyRobotOptions ro;
  if (arm) {
    // The whole arm welded at the origin (the world frame is the robot's root frame); contact on
    // the hand subtree only.
    for (int l : robot.subtree_links(hand)) ro.contact_links.push_back(robot.links[l].name);
  } else {
    ro.root_link = o.hand_link;
    ro.base = robot::SimbodyRobotOptions::Base::kTranslation;
    ro.ground_T_root = robot::to_simtk(world_T_hand);
  }
  ro.add_contact = true;
  // Stiffer, thinner pads than the objects' layer: the squeeze sinks less into the pads.
  ro.contact_material = SimTK::ContactMaterial(10 * kContactStiffnessPa, kContactDissipation, o.finger_friction,
                                               0.8 * o.finger_friction, 0.0);
  ro.contact_thickness_m = 0.01;
  ro.contact_box_divisions = o.hand_box_divisions;
  built_ = robot::add_robot_to_system(robot, matter_, forces_, ro);
  hand_ = &matter_.getMobilizedBody(built_.link_body[hand]);
  finger_[0] = &matter_.getMobilizedBody(built_.joint_body[j1]);
  finger_[1] = &matter_.getMobilizedBody(built_.joint_body[j2]);
  double hand_mass = 0.0;
  for (int l : robot.subtree_links(hand)) hand_mass += robot.links[l].mass_kg;
  const Eigen::Vector3d g_comp = hand_mass * 9.81 * up_F_;
  if (arm) {
    ArmControlGains gains;
    gains.finger_force_n = o.finger_force_n;
    arm_ctrl_ = new ArmTracker(matter_, gravity_, *arm, built_, {o.finger_joints[0], o.finger_joints[1]}, gains);
    SimTK::Force::Custom(forces_, arm_ctrl_);  // the force subsystem owns it
  } else {
    hand_ctrl_ = new HandController(*hand_, *finger_[0], *finger_[1], SimTK::Vec3(g_comp.x(), g_comp.y(), g_comp.z()),
                                    o.finger_force_n);
    SimTK::Force::Custom(forces_, hand_ctrl_);  // the force subsystem owns it
  }

  // Contact facts: which scene object (index) or hand link a contact surface belongs to.
  object_of_body_.assign(matter_.getNumBodies(), -1);
  for (size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i]) object_of_body_[bodies_[i]->getMobilizedBodyIndex()] = static_cast<int>(i);
  is_hand_body_.assign(matter_.getNumBodies(), false);
  for (int l : robot.subtree_links(hand))
    if (built_.link_body[l].isValid()) is_hand_body_[built_.link_body[l]] = true;
}

TrialSystem::~TrialSystem() = default;

SimTK::State TrialSystem::initial_state() {
  SimTK::State state = system_.realizeTopology();
  system_.realizeModel(state);
  for (size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i]) bodies_[i]->setQToFitTransform(state, robot::to_simtk(scene_.objects[i].world_T_object));
  if (arm_) {
    set_arm_q(matter_, *arm_, built_, plan_->q_pregrasp, state);
    arm_ctrl_->follow(&plan_->approach, 0.0);
  } else {
    const SimTK::Vec3 pregrasp = pregrasp_F();
    for (int i = 0; i < 3; ++i) hand_->setOneQ(state, i, pregrasp[i]);
    hand_ctrl_->hand_q_goal = pregrasp;
  }
  finger_[0]->setOneQ(state, 0, finger_open_m_);
  finger_[1]->setOneQ(state, 0, finger_open_m_);
  set_finger_goal(finger_open_m_);
  return state;
}

SimTK::Vec3 TrialSystem::lift_F() const {
  return SimTK::Vec3(options_.lift_m * up_F_.x(), options_.lift_m * up_F_.y(), options_.lift_m * up_F_.z());
}

void TrialSystem::set_finger_goal(double q_m) { (arm_ ? arm_ctrl_->finger_q_goal : hand_ctrl_->finger_q_goal) = q_m; }

void TrialSystem::set_hand_goal(const SimTK::Vec3& position_F, const SimTK::Vec3& velocity_F) {
  if (!hand_ctrl_) throw std::logic_error("TrialSystem::set_hand_goal: the full arm follows its plan");
  hand_ctrl_->hand_q_goal = position_F;
  hand_ctrl_->hand_v_goal = velocity_F;
}

void TrialSystem::follow_lift(double t_start) {
  if (!arm_ctrl_) throw std::logic_error("TrialSystem::follow_lift: the floating hand has no plan");
  arm_ctrl_->follow(&plan_->lift, t_start);
}

double TrialSystem::finger_q_m(const SimTK::State& s, int finger) const { return finger_[finger]->getOneQ(s, 0); }

double TrialSystem::finger_opening_m(const SimTK::State& s) const { return finger_q_m(s, 0) + finger_q_m(s, 1); }

int TrialSystem::fingers_on_target(const SimTK::State& st, std::vector<int>* others) const {
  bool finger_on[2] = {false, false};
  const SimTK::ContactSnapshot& snap = tracker_.getActiveContacts(st);
  for (int c = 0; c < snap.getNumContacts(); ++c) {
    const SimTK::Contact& k = snap.getContact(c);
    if (k.getCondition() != SimTK::Contact::Ongoing && k.getCondition() != SimTK::Contact::NewContact) continue;
    SimTK::MobilizedBodyIndex b1 = tracker_.getMobilizedBody(k.getSurface1()).getMobilizedBodyIndex();
    SimTK::MobilizedBodyIndex b2 = tracker_.getMobilizedBody(k.getSurface2()).getMobilizedBodyIndex();
    if (!is_hand_body_[b1]) std::swap(b1, b2);
    if (!is_hand_body_[b1] || object_of_body_[b2] < 0) continue;
    const size_t obj = static_cast<size_t>(object_of_body_[b2]);
    if (scene_.objects[obj].id == scene_.target_id) {
      if (b1 == finger_[0]->getMobilizedBodyIndex()) finger_on[0] = true;
      if (b1 == finger_[1]->getMobilizedBodyIndex()) finger_on[1] = true;
    } else if (others && std::find(others->begin(), others->end(), scene_.objects[obj].id) == others->end()) {
      others->push_back(scene_.objects[obj].id);
    }
  }
  return int(finger_on[0]) + int(finger_on[1]);
}

Pose TrialSystem::object_pose(const SimTK::State& s, size_t i) const {
  return bodies_[i] ? robot::from_simtk(bodies_[i]->getBodyTransform(s)) : scene_.objects[i].world_T_object;
}

Eigen::Vector3d TrialSystem::object_centre(const SimTK::State& s, size_t i) const {
  return object_pose(s, i) * scene_.objects[i].model.bounds_centre_m;
}

Pose TrialSystem::hand_pose(const SimTK::State& s) const { return robot::from_simtk(hand_->getBodyTransform(s)); }

double TrialSystem::tracking_error_rad(const SimTK::State& s) const { return arm_ctrl_ ? arm_ctrl_->tracking_error(s) : 0.0; }

Eigen::VectorXd TrialSystem::arm_q(const SimTK::State& s) const { return arm_ctrl_ ? arm_ctrl_->q(s) : Eigen::VectorXd(); }

}  // namespace agdds::arm_sim
