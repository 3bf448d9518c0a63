#include "agdds/arm_sim/grasp_trial.hpp"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <stdexcept>

#include "contact_model.hpp"

namespace agdds::arm_sim {
namespace {

// Position control of the floating hand (3 translations) and force-limited finger control. The
// setpoints live here, outside the State: safe because the integrator does not interpolate and the
// trial advances in 10 ms ticks (platform-notes, Simbody section).
class HandController : public SimTK::Force::Custom::Implementation {
 public:
  HandController(const SimTK::MobilizedBody& hand, const SimTK::MobilizedBody& f1, const SimTK::MobilizedBody& f2,
                 SimTK::Vec3 gravity_comp_F, double finger_force_n)
      : hand_(hand), f1_(f1), f2_(f2), gravity_comp_F_(gravity_comp_F), finger_force_n_(finger_force_n) {}

  SimTK::Vec3 hand_q_goal{0};
  double finger_q_goal = 0.04;

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobility_forces) const override {
    constexpr double kp = 3000.0, kd = 100.0;  // N/m, N s/m: ~10 Hz for the 0.8 kg hand
    for (int i = 0; i < 3; ++i) {
      const double f = kp * (hand_q_goal[i] - hand_.getOneQ(s, i)) - kd * hand_.getOneU(s, i) + gravity_comp_F_[i];
      hand_.applyOneMobilityForce(s, SimTK::MobilizerUIndex(i), f, mobility_forces);
    }
    for (const SimTK::MobilizedBody* f : {&f1_, &f2_}) {
      const double cmd = 2000.0 * (finger_q_goal - f->getOneQ(s, 0)) - 20.0 * f->getOneU(s, 0);
      f->applyOneMobilityForce(s, SimTK::MobilizerUIndex(0), std::clamp(cmd, -finger_force_n_, finger_force_n_),
                               mobility_forces);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::MobilizedBody& hand_;
  const SimTK::MobilizedBody& f1_;
  const SimTK::MobilizedBody& f2_;
  SimTK::Vec3 gravity_comp_F_;
  double finger_force_n_;
};

double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace

const char* outcome_name(GraspOutcome o) {
  switch (o) {
    case GraspOutcome::kSuccess: return "success";
    case GraspOutcome::kDrop: return "drop";
    case GraspOutcome::kFail: return "fail";
  }
  return "?";
}

GraspTrialResult run_floating_grasp_trial(const Scene& scene, const robot::RobotDescription& robot,
                                          const GraspCandidate& grasp, const GraspTrialOptions& o) {
  const double cpu0 = cpu_seconds();
  const Eigen::Matrix3d Rg = grasp.world_T_tcp.linear();
  if (!grasp.world_T_tcp.matrix().allFinite() || (Rg.transpose() * Rg - Eigen::Matrix3d::Identity()).norm() > 1e-6)
    throw std::invalid_argument("run_floating_grasp_trial: grasp pose is not a finite rigid transform");
  const SceneObject& target = scene.object(scene.target_id);  // throws without a target
  const int hand = robot.link_index(o.hand_link), tcp = robot.link_index(o.tcp_link);
  const int j1 = robot.joint_index(o.finger_joints[0]), j2 = robot.joint_index(o.finger_joints[1]);
  // hand_T_tcp from the fixed joints between them.
  Pose hand_T_tcp = Pose::Identity();
  for (int l = tcp; l != hand; l = robot.joints[robot.links[l].parent_joint].parent_link) {
    if (robot.links[l].parent_joint < 0) throw std::invalid_argument("run_floating_grasp_trial: tcp is not below the hand");
    hand_T_tcp = robot.joints[robot.links[l].parent_joint].parent_T_joint * hand_T_tcp;
  }
  const Pose world_T_hand = grasp.world_T_tcp * hand_T_tcp.inverse(Eigen::Isometry);

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::ContactTrackerSubsystem tracker(system);
  SimTK::CompliantContactSubsystem contact(system, tracker);
  // Low transition velocity: a held object creeps at about this speed (platform-notes).
  contact.setTransitionVelocity(1e-3);
  SimTK::Force::Gravity(forces, matter, -SimTK::ZAxis, 9.81);
  add_table_surface(matter, scene.table);
  std::vector<SimTK::MobilizedBody::Free> bodies;
  for (const SceneObject& obj : scene.objects) bodies.push_back(add_object_body(matter, obj.model));

  robot::SimbodyRobotOptions ro;
  ro.root_link = o.hand_link;
  ro.base = robot::SimbodyRobotOptions::Base::kTranslation;
  ro.ground_T_root = robot::to_simtk(world_T_hand);
  ro.add_contact = true;
  // Stiffer, thinner pads than the objects' layer: the squeeze sinks less into the pads.
  ro.contact_material = SimTK::ContactMaterial(10 * kContactStiffnessPa, kContactDissipation, o.finger_friction,
                                               0.8 * o.finger_friction, 0.0);
  ro.contact_thickness_m = 0.01;
  const robot::SimbodyRobot built = robot::add_robot_to_system(robot, matter, forces, ro);
  const SimTK::MobilizedBody& hand_mb = matter.getMobilizedBody(built.link_body[hand]);
  const SimTK::MobilizedBody& f1 = matter.getMobilizedBody(built.joint_body[j1]);
  const SimTK::MobilizedBody& f2 = matter.getMobilizedBody(built.joint_body[j2]);
  double hand_mass = 0.0;
  for (int l : robot.subtree_links(hand)) hand_mass += robot.links[l].mass_kg;
  const Eigen::Vector3d up_F = Rg.transpose() * Eigen::Vector3d::UnitZ();  // F has the hand's (= grasp's) axes
  const Eigen::Vector3d g_comp = hand_mass * 9.81 * up_F;
  auto* ctrl = new HandController(hand_mb, f1, f2, SimTK::Vec3(g_comp.x(), g_comp.y(), g_comp.z()), o.finger_force_n);
  SimTK::Force::Custom(forces, ctrl);  // the force subsystem owns ctrl

  SimTK::State state = system.realizeTopology();
  system.realizeModel(state);
  for (size_t i = 0; i < bodies.size(); ++i) bodies[i].setQToFitTransform(state, robot::to_simtk(scene.objects[i].world_T_object));
  const SimTK::Vec3 pregrasp(0, 0, -o.pregrasp_m);
  for (int i = 0; i < 3; ++i) hand_mb.setOneQ(state, i, pregrasp[i]);
  f1.setOneQ(state, 0, 0.04);
  f2.setOneQ(state, 0, 0.04);
  ctrl->hand_q_goal = pregrasp;
  ctrl->finger_q_goal = 0.04;

  SimTK::CPodesIntegrator integ(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  integ.setAccuracy(1e-2);
  integ.setAllowInterpolation(false);
  integ.setMaximumStepSize(0.01);
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(state);

  size_t target_index = 0;
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.objects[i].id == scene.target_id) target_index = i;
  auto centre_of = [&](size_t i) {
    const Pose T = robot::from_simtk(bodies[i].getBodyTransform(integ.getState()));
    return T * scene.objects[i].model.bounds_centre_m;
  };
  std::vector<Eigen::Vector3d> start(scene.objects.size());
  for (size_t i = 0; i < start.size(); ++i) start[i] = scene.objects[i].world_T_object * scene.objects[i].model.bounds_centre_m;
  (void)target;

  // Schedule (s): approach 0-0.3, close 0.3-0.6, lift 0.6-1.0, hold 1.0-1.3.
  const double t_approach = 0.3, t_close = 0.6, t_lift = 1.0, t_end = 1.3;
  const SimTK::Vec3 lift(o.lift_m * up_F.x(), o.lift_m * up_F.y(), o.lift_m * up_F.z());
  GraspTrialResult r;
  for (double t = 0.01; t <= t_end + 1e-9; t += 0.01) {
    if (t <= t_approach) {
      ctrl->hand_q_goal = pregrasp * (1.0 - t / t_approach);
    } else if (t <= t_close) {
      ctrl->hand_q_goal = SimTK::Vec3(0);
      ctrl->finger_q_goal = 0.0;
    } else if (t <= t_lift) {
      ctrl->hand_q_goal = lift * ((t - t_close) / (t_lift - t_close));
    } else {
      ctrl->hand_q_goal = lift;
    }
    ts.stepTo(t);
    const SimTK::State& s = integ.getState();
    if (std::abs(t - t_close) < 5e-3) r.closed_width_m = f1.getOneQ(s, 0) + f2.getOneQ(s, 0);
    r.target_max_displacement_m = std::max(r.target_max_displacement_m, (centre_of(target_index) - start[target_index]).norm());
  }
  const SimTK::State& s = integ.getState();
  r.final_width_m = f1.getOneQ(s, 0) + f2.getOneQ(s, 0);
  r.target_lift_m = centre_of(target_index).z() - start[target_index].z();
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (i != target_index && centre_of(i).z() - start[i].z() > 0.5 * o.lift_m) r.lifted_other_id = scene.objects[i].id;
  r.simulated_s = s.getTime();
  r.cpu_s = cpu_seconds() - cpu0;

  constexpr double kClosedOnNothingM = 0.003;
  if (r.target_lift_m > 0.5 * o.lift_m && r.final_width_m > kClosedOnNothingM) {
    r.outcome = GraspOutcome::kSuccess;
    r.detail = "target held " + std::to_string(r.target_lift_m) + " m above its start";
  } else if (r.closed_width_m < kClosedOnNothingM && r.target_max_displacement_m < 0.01 && r.lifted_other_id < 0) {
    r.outcome = GraspOutcome::kFail;
    r.detail = "fingers closed on nothing";
  } else {
    r.outcome = GraspOutcome::kDrop;
    r.detail = r.lifted_other_id >= 0 ? "lifted another object (id " + std::to_string(r.lifted_other_id) + ")"
                                      : "target touched or lifted, then lost";
  }
  return r;
}

}  // namespace agdds::arm_sim
