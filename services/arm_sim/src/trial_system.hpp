#pragma once
// Internal: the Simbody system of one grasp trial, built once and then driven by the schedule in
// grasp_trial.cpp (which only moves set points and reads contact facts). Compile with
// AGDDS_SIMBODY_COMPILE_OPTIONS.
//  - the table; each scene object free, a fixed support or left out (GraspTrialOptions::clutter);
//  - the hand alone on a position-controlled translation base at the pregrasp (floating), or the
//    whole arm at the plan's pregrasp configuration tracking its approach (full arm);
//  - fingers open to the candidate's opening, force-limited.

#include <memory>
#include <optional>
#include <vector>

#include <Simbody.h>

#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/robot/simbody_robot.hpp"
#include "arm_control.hpp"

namespace agdds::arm_sim {

class HandController;  // the floating hand's position control (trial_system.cpp)

class TrialSystem {
 public:
  /// Throws std::invalid_argument for a grasp that is not a finite rigid transform, a non-positive
  /// opening, a scene without its target or a tcp that is not below the hand. `arm` and `plan`
  /// are both null (floating hand) or both set (full arm).
  TrialSystem(const Scene& scene, const robot::RobotDescription& robot, const GraspCandidate& grasp,
              const GraspTrialOptions& options, const robot::RobotModel* arm, const ArmGraspPlan* plan);
  TrialSystem(const TrialSystem&) = delete;
  TrialSystem& operator=(const TrialSystem&) = delete;
  ~TrialSystem();

  /// Objects at the scene's poses, the hand (or arm) at the pregrasp, fingers open.
  SimTK::State initial_state();

  bool full_arm() const { return arm_ != nullptr; }
  int free_objects() const { return free_objects_; }
  int support_objects() const { return support_objects_; }
  size_t target_index() const { return target_index_; }
  /// The pregrasp offset and the lift in F, the frame at the grasp with the grasp's axes (the
  /// floating hand's set points are in F).
  SimTK::Vec3 pregrasp_F() const { return SimTK::Vec3(0, 0, -options_.pregrasp_m); }
  SimTK::Vec3 lift_F() const;
  double finger_open_m() const { return finger_open_m_; }

  // Set points, for the tick about to run (see GraspSchedule::floating_hand_set_point).
  void set_finger_goal(double q_m);
  void set_hand_goal(const SimTK::Vec3& position_F, const SimTK::Vec3& velocity_F);  ///< floating hand only
  void follow_lift(double t_start);                                                 ///< full arm only

  // Facts of a state.
  double finger_opening_m(const SimTK::State& s) const;
  double finger_q_m(const SimTK::State& s, int finger) const;
  /// Fingers (0-2) touching the target; ids of other objects the hand touches go to `others`.
  int fingers_on_target(const SimTK::State& s, std::vector<int>* others) const;
  /// Bounds centre of scene object i (its scene pose when it is not simulated as free).
  Eigen::Vector3d object_centre(const SimTK::State& s, size_t i) const;
  Pose object_pose(const SimTK::State& s, size_t i) const;
  Pose hand_pose(const SimTK::State& s) const;
  double tracking_error_rad(const SimTK::State& s) const;  ///< full arm only, else 0
  Eigen::VectorXd arm_q(const SimTK::State& s) const;      ///< full arm only, else empty

  SimTK::MultibodySystem& system() { return system_; }

 private:
  const Scene& scene_;
  const GraspTrialOptions& options_;
  const robot::RobotModel* arm_;
  const ArmGraspPlan* plan_;
  Eigen::Vector3d up_F_;
  double finger_open_m_ = 0.0;
  size_t target_index_ = 0;
  int free_objects_ = 0, support_objects_ = 0;

  SimTK::MultibodySystem system_;
  SimTK::SimbodyMatterSubsystem matter_{system_};
  SimTK::GeneralForceSubsystem forces_{system_};
  SimTK::ContactTrackerSubsystem tracker_{system_};
  SimTK::CompliantContactSubsystem contact_{system_, tracker_};
  SimTK::Force::Gravity gravity_{forces_, matter_, -SimTK::ZAxis, 9.81};
  std::vector<std::optional<SimTK::MobilizedBody::Free>> bodies_;  ///< free objects only
  robot::SimbodyRobot built_;
  const SimTK::MobilizedBody* hand_ = nullptr;
  const SimTK::MobilizedBody* finger_[2] = {nullptr, nullptr};
  HandController* hand_ctrl_ = nullptr;  ///< owned by the force subsystem
  ArmTracker* arm_ctrl_ = nullptr;       ///< owned by the force subsystem
  std::vector<int> object_of_body_;      ///< scene object index of each mobilized body, or -1
  std::vector<bool> is_hand_body_;
};

}  // namespace agdds::arm_sim
