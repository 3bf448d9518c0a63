#include "agdds/arm_sim/grasp_trial.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <optional>
#include <stdexcept>

#include "agdds/arm_sim/grasp_precheck.hpp"
#include "agdds/robot/inverse_kinematics.hpp"
#include "arm_control.hpp"
#include "contact_model.hpp"
#include "cpu_time.hpp"

namespace agdds::arm_sim {
namespace {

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

double preshape_opening(double width_m, double margin_m) {
  const double full = 2 * kFingerStrokeM;
  return width_m > 0 && std::isfinite(width_m) ? std::min(full, width_m + margin_m) : full;
}


namespace {

// One trial; the hand is floating (arm == nullptr) or moved by the whole arm along `plan`.
GraspTrialResult run_trial(const Scene& scene, const robot::RobotDescription& robot, const GraspCandidate& grasp,
                           const GraspTrialOptions& o, const robot::RobotModel* arm, const ArmGraspPlan* plan) {
  const double cpu0 = cpu_seconds();
  const Eigen::Matrix3d Rg = grasp.world_T_tcp.linear();
  if (!grasp.world_T_tcp.matrix().allFinite() || (Rg.transpose() * Rg - Eigen::Matrix3d::Identity()).norm() > 1e-6)
    throw std::invalid_argument("run_floating_grasp_trial: grasp pose is not a finite rigid transform");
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
  const double finger_open = grasp.finger_q_m();

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::ContactTrackerSubsystem tracker(system);
  SimTK::CompliantContactSubsystem contact(system, tracker);
  // Friction transition velocity: a held object creeps at about this speed (docs/arm_sim.md).
  contact.setTransitionVelocity(o.transition_velocity_mps);
  const SimTK::Force::Gravity gravity(forces, matter, -SimTK::ZAxis, 9.81);
  add_table_surface(matter, scene.table);
  const Eigen::Vector3d up_F = Rg.transpose() * Eigen::Vector3d::UnitZ();  // F has the hand's (= grasp's) axes
  const std::vector<Role> roles =
      object_roles(scene, hand_boxes_in_tcp(robot, hand, hand_T_tcp, finger_open), grasp.world_T_tcp, o);
  // bodies[i] is valid for free objects only.
  std::vector<std::optional<SimTK::MobilizedBody::Free>> bodies(scene.objects.size());
  GraspTrialResult r;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    if (roles[i] == Role::kFree) {
      bodies[i] = add_object_body(matter, scene.objects[i].model);
      ++r.free_objects;
    } else if (roles[i] == Role::kSupport) {
      add_fixed_object_surfaces(matter, scene.objects[i]);
      ++r.support_objects;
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
  const robot::SimbodyRobot built = robot::add_robot_to_system(robot, matter, forces, ro);
  const SimTK::MobilizedBody& hand_mb = matter.getMobilizedBody(built.link_body[hand]);
  const SimTK::MobilizedBody& f1 = matter.getMobilizedBody(built.joint_body[j1]);
  const SimTK::MobilizedBody& f2 = matter.getMobilizedBody(built.joint_body[j2]);
  double hand_mass = 0.0;
  for (int l : robot.subtree_links(hand)) hand_mass += robot.links[l].mass_kg;
  const Eigen::Vector3d g_comp = hand_mass * 9.81 * up_F;
  HandController* ctrl = nullptr;
  ArmTracker* arm_ctrl = nullptr;
  if (arm) {
    ArmControlGains gains;
    gains.finger_force_n = o.finger_force_n;
    arm_ctrl = new ArmTracker(matter, gravity, *arm, built, {o.finger_joints[0], o.finger_joints[1]}, gains);
    SimTK::Force::Custom(forces, arm_ctrl);  // the force subsystem owns it
  } else {
    ctrl = new HandController(hand_mb, f1, f2, SimTK::Vec3(g_comp.x(), g_comp.y(), g_comp.z()), o.finger_force_n);
    SimTK::Force::Custom(forces, ctrl);  // the force subsystem owns it
  }
  double& finger_q_goal = arm ? arm_ctrl->finger_q_goal : ctrl->finger_q_goal;

  SimTK::State state = system.realizeTopology();
  system.realizeModel(state);
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i]) bodies[i]->setQToFitTransform(state, robot::to_simtk(scene.objects[i].world_T_object));
  const SimTK::Vec3 pregrasp(0, 0, -o.pregrasp_m);
  if (arm) {
    set_arm_q(matter, *arm, built, plan->q_pregrasp, state);
    arm_ctrl->follow(&plan->approach, 0.0);
  } else {
    for (int i = 0; i < 3; ++i) hand_mb.setOneQ(state, i, pregrasp[i]);
    ctrl->hand_q_goal = pregrasp;
  }
  f1.setOneQ(state, 0, finger_open);
  f2.setOneQ(state, 0, finger_open);
  finger_q_goal = finger_open;

  SimTK::CPodesIntegrator integ(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  integ.setAccuracy(o.accuracy);
  integ.setAllowInterpolation(false);
  integ.setMaximumStepSize(0.01);
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(state);

  size_t target_index = 0;
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].id == scene.target_id) target_index = i;
  auto centre_of = [&](size_t i) {
    const Pose T = bodies[i] ? robot::from_simtk(bodies[i]->getBodyTransform(integ.getState())) : scene.objects[i].world_T_object;
    return T * scene.objects[i].model.bounds_centre_m;
  };
  // Contact facts: which scene object (index) or finger a contact surface belongs to.
  std::vector<int> object_of_body(matter.getNumBodies(), -1);
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i]) object_of_body[bodies[i]->getMobilizedBodyIndex()] = static_cast<int>(i);
  std::vector<bool> is_hand_body(matter.getNumBodies(), false);
  for (int l : robot.subtree_links(hand))
    if (built.link_body[l].isValid()) is_hand_body[built.link_body[l]] = true;
  // Fingers (0-2) touching the target in `st`; ids of other objects the hand touches go to `others`.
  auto fingers_on_target = [&](const SimTK::State& st, std::vector<int>* others) {
    std::vector<bool> finger_on(2, false);
    const SimTK::ContactSnapshot& snap = tracker.getActiveContacts(st);
    for (int c = 0; c < snap.getNumContacts(); ++c) {
      const SimTK::Contact& k = snap.getContact(c);
      if (k.getCondition() != SimTK::Contact::Ongoing && k.getCondition() != SimTK::Contact::NewContact) continue;
      SimTK::MobilizedBodyIndex b1 = tracker.getMobilizedBody(k.getSurface1()).getMobilizedBodyIndex();
      SimTK::MobilizedBodyIndex b2 = tracker.getMobilizedBody(k.getSurface2()).getMobilizedBodyIndex();
      if (!is_hand_body[b1]) std::swap(b1, b2);
      if (!is_hand_body[b1] || object_of_body[b2] < 0) continue;
      const size_t obj = static_cast<size_t>(object_of_body[b2]);
      if (scene.objects[obj].id == scene.target_id) {
        if (b1 == f1.getMobilizedBodyIndex()) finger_on[0] = true;
        if (b1 == f2.getMobilizedBodyIndex()) finger_on[1] = true;
      } else if (others && std::find(others->begin(), others->end(), scene.objects[obj].id) == others->end()) {
        others->push_back(scene.objects[obj].id);
      }
    }
    return int(finger_on[0]) + int(finger_on[1]);
  };
  std::vector<Eigen::Vector3d> start(scene.objects.size());
  for (size_t i = 0; i < start.size(); ++i) start[i] = scene.objects[i].world_T_object * scene.objects[i].model.bounds_centre_m;

  const double t_approach = GraspSchedule::t_approach, t_close = GraspSchedule::t_close;
  const double t_lift = GraspSchedule::t_lift, t_end = GraspSchedule::t_end;
  const SimTK::Vec3 lift(o.lift_m * up_F.x(), o.lift_m * up_F.y(), o.lift_m * up_F.z());
  TrialFacts facts;
  facts.commanded_lift_m = o.lift_m;
  // After closing: the fingers hold something, by their opening or by touching the target (a thin
  // wall squeezed below 3 mm: a bowl's 4 mm rim ended at 2.9-3.5 mm).
  bool held = false;
  for (double t = 0.01; t <= t_end + 1e-9; t += 0.01) {
    // Set points for the tick ending at t (the arm's trajectories are functions of time already).
    if (t > t_approach && t <= t_close + 1e-9) finger_q_goal = 0.0;
    if (arm) {
      if (t > t_close + 1e-9 && t <= t_close + 0.01 + 1e-9) arm_ctrl->follow(&plan->lift, t_close);
    } else if (t <= t_approach) {
      ctrl->hand_q_goal = pregrasp * (1.0 - t / t_approach);
      ctrl->hand_v_goal = -pregrasp / t_approach;
    } else if (t <= t_close) {
      ctrl->hand_q_goal = SimTK::Vec3(0);
      ctrl->hand_v_goal = SimTK::Vec3(0);
    } else if (t <= t_lift) {
      ctrl->hand_q_goal = lift * ((t - t_close) / (t_lift - t_close));
      ctrl->hand_v_goal = lift / (t_lift - t_close);
    } else {
      ctrl->hand_q_goal = lift;
      ctrl->hand_v_goal = SimTK::Vec3(0);
    }
    ts.stepTo(t);
    const SimTK::State& s = integ.getState();
    if (arm) r.max_tracking_error_rad = std::max(r.max_tracking_error_rad, arm_ctrl->tracking_error(s));
    r.target_max_displacement_m = std::max(r.target_max_displacement_m, (centre_of(target_index) - start[target_index]).norm());
    if (o.stop_when_decided && t > t_close + 5e-3 && held && f1.getOneQ(s, 0) + f2.getOneQ(s, 0) < kClosedOnNothingM &&
        fingers_on_target(s, nullptr) == 0) {
      // The fingers held something after closing and have now closed on nothing: whatever the
      // rest of the lift does, the outcome is Drop.
      facts.stop = TrialFacts::Stop::kLostDuringLift;
      break;
    }
    if (std::abs(t - t_close) < 5e-3) {
      r.closed_width_m = f1.getOneQ(s, 0) + f2.getOneQ(s, 0);
      r.fingers_on_target = fingers_on_target(s, &r.touched_other_ids);
      held = r.closed_width_m >= kClosedOnNothingM || r.fingers_on_target > 0;
      // Closed on nothing (and not touching the target): nothing the rest of the trial does
      // changes the outcome (classify_outcome). Pile grasps often end so.
      if (o.stop_when_decided && !held) {
        facts.stop = TrialFacts::Stop::kEmptyAfterClosing;
        break;
      }
    }
  }
  const SimTK::State& s = integ.getState();
  r.final_width_m = f1.getOneQ(s, 0) + f2.getOneQ(s, 0);
  r.target_lift_m = centre_of(target_index).z() - start[target_index].z();
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (i != target_index && centre_of(i).z() - start[i].z() > 0.5 * o.lift_m) r.lifted_other_id = scene.objects[i].id;
  r.simulated_s = s.getTime();
  for (size_t i = 0; i < scene.objects.size(); ++i)
    r.final_world_T_object.push_back(bodies[i] ? robot::from_simtk(bodies[i]->getBodyTransform(s)) : scene.objects[i].world_T_object);
  r.final_world_T_hand = robot::from_simtk(hand_mb.getBodyTransform(s));
  r.final_finger_q_m[0] = f1.getOneQ(s, 0);
  r.final_finger_q_m[1] = f2.getOneQ(s, 0);
  if (arm) r.final_q = arm_ctrl->q(s);
  r.cpu_s = cpu_seconds() - cpu0;

  facts.held_after_closing = held;
  facts.target_max_displacement_m = r.target_max_displacement_m;
  facts.target_lift_m = r.target_lift_m;
  facts.final_width_m = r.final_width_m;
  facts.fingers_on_target_at_end = fingers_on_target(s, nullptr);
  facts.lifted_other_id = r.lifted_other_id;
  facts.simulated_s = r.simulated_s;
  ClassifiedOutcome c = classify_outcome(facts);
  r.outcome = c.outcome;
  r.detail = std::move(c.detail);
  return r;
}

}  // namespace

Scene scene_after_trial(const Scene& scene, const GraspTrialResult& result) {
  Scene after = scene;
  for (size_t i = 0; i < after.objects.size() && i < result.final_world_T_object.size(); ++i)
    after.objects[i].world_T_object = result.final_world_T_object[i];
  return after;
}

GraspTrialResult run_floating_grasp_trial(const Scene& scene, const robot::RobotDescription& robot,
                                          const GraspCandidate& grasp, const GraspTrialOptions& o) {
  return run_trial(scene, robot, grasp, o, nullptr, nullptr);
}

GraspTrialResult run_arm_grasp_trial(const Scene& scene, const robot::RobotModel& model, const ArmGraspPlan& plan,
                                     const GraspCandidate& grasp, const GraspTrialOptions& o) {
  if (!plan.ok()) throw std::invalid_argument("run_arm_grasp_trial: no plan (" + plan.reason + ")");
  if (plan.q_pregrasp.size() != model.dof())
    throw std::invalid_argument("run_arm_grasp_trial: plan size differs from the robot's dof");
  return run_trial(scene, model.description(), grasp, o, &model, &plan);
}

ArmGraspPlan plan_arm_grasp(const robot::RobotModel& model, const Eigen::VectorXd& q_seed, const GraspCandidate& grasp,
                            const GraspTrialOptions& o, double descent_m) {
  ArmGraspPlan plan;
  const int tcp = model.description().link_index(o.tcp_link);
  const Pose& g = grasp.world_T_tcp;
  const Eigen::Vector3d approach = g.linear().col(2);
  // Fingers open in every waypoint (the tracker drives the fingers separately anyway).
  auto open = [&](Eigen::VectorXd q) {
    for (const auto& f : o.finger_joints) q[model.q_index(f)] = grasp.finger_q_m();
    return q;
  };
  const Eigen::Vector3d start = g.translation() - o.pregrasp_m * approach;  // the pregrasp
  robot::IkOptions ik;
  ik.initial_q = q_seed;
  ik.random_seeds = 6;
  Pose pose = g;
  pose.translation() = start;
  robot::IkResult r = robot::solve_ik(model, tcp, pose, ik);
  if (!r.reachable) {
    plan.reason = "pregrasp unreachable: " + r.reason;
    return plan;
  }
  plan.q_pregrasp = open(r.q);
  // Each further pose from the previous solution only: a continuous path or none.
  ik.random_seeds = 0;
  constexpr double kMaxJumpRad = 0.2;
  auto line = [&](const Eigen::Vector3d& from, const Eigen::Vector3d& to, int steps, const Eigen::VectorXd& q_from,
                  const char* what, std::vector<Eigen::VectorXd>* out) {
    out->assign(1, q_from);
    for (int k = 1; k <= steps; ++k) {
      pose.translation() = from + (to - from) * (static_cast<double>(k) / steps);
      ik.initial_q = out->back();
      r = robot::solve_ik(model, tcp, pose, ik);
      if (!r.reachable) {
        plan.reason = std::string(what) + " unreachable at step " + std::to_string(k) + ": " + r.reason;
        return false;
      }
      if ((r.q - out->back()).cwiseAbs().maxCoeff() > kMaxJumpRad) {
        plan.reason = std::string(what) + ": the IK solution jumps between branches at step " + std::to_string(k);
        return false;
      }
      out->push_back(open(r.q));
    }
    return true;
  };
  auto cm_steps = [](double length_m) { return std::max(1, static_cast<int>(std::ceil(length_m / 0.01))); };
  std::vector<Eigen::VectorXd> approach_q, lift_q;
  const Eigen::Vector3d lifted = g.translation() + Eigen::Vector3d(0, 0, o.lift_m);
  if (!line(start, g.translation(), cm_steps(o.pregrasp_m), plan.q_pregrasp, "approach", &approach_q)) return plan;
  if (!line(g.translation(), lifted, cm_steps(o.lift_m), approach_q.back(), "lift", &lift_q)) return plan;
  // The descent, computed outward from the pregrasp (continuous with it), then reversed.
  if (descent_m > 0) {
    if (line(start, start - descent_m * approach, cm_steps(descent_m), plan.q_pregrasp, "descent", &plan.descent))
      std::reverse(plan.descent.begin(), plan.descent.end());
    else
      plan.descent.clear();
    plan.reason.clear();
  }
  using Timing = robot::JointTrajectory::Timing;
  plan.approach = robot::JointTrajectory(approach_q, GraspSchedule::t_approach, Timing::kLinear);
  plan.lift = robot::JointTrajectory(lift_q, GraspSchedule::t_lift - GraspSchedule::t_close, Timing::kLinear);
  return plan;
}

}  // namespace agdds::arm_sim
