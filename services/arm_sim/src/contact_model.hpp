#pragma once
// Internal: the contact model shared by scene settling and grasp trials (Simbody; compile with
// AGDDS_SIMBODY_COMPILE_OPTIONS).

#include "agdds/arm_sim/scene.hpp"
#include "agdds/robot/simbody_robot.hpp"

namespace agdds::arm_sim {

// Changing anything here moves resting poses: change kSettleVersion (scene_settling.hpp) too.
// Stiff enough that a 0.4 kg object sinks about a millimetre into the table, soft enough for
// CPodes to take millisecond steps (a 1 cm layer was twice as slow to settle).
constexpr double kContactStiffnessPa = 1e6;
constexpr double kContactDissipation = 3.0;  // 1/(m/s)
constexpr double kContactThicknessM = 0.05;
constexpr double kTableFriction = 0.8;

/// Elastic-foundation material with static friction mu and dynamic 0.8 mu.
SimTK::ContactMaterial contact_material(double mu);
/// The table top as a half-space on Ground.
void add_table_surface(SimTK::SimbodyMatterSubsystem& matter, const Table& table);
/// A free body with the object's mass properties and one mesh contact surface per part, at rest.
SimTK::MobilizedBody::Free add_object_body(SimTK::SimbodyMatterSubsystem& matter, const ObjectModel& model);
/// The object's contact parts fixed at its scene pose as surfaces of Ground: they push free
/// bodies but cost nothing against the table or each other (same body).
void add_fixed_object_surfaces(SimTK::SimbodyMatterSubsystem& matter, const SceneObject& object);

}  // namespace agdds::arm_sim
