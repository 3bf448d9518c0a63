#include "scene_settling.hpp"

#include "agdds/robot/simbody_robot.hpp"  // Simbody.h and the Eigen <-> SimTK conversions

namespace agdds::arm_sim {
namespace {

// Stiff enough that a 0.4 kg object sinks well under a millimetre into the table, soft enough for
// CPodes to take millisecond steps. The elastic-foundation layer is thin like a rubbery skin.
constexpr double kStiffnessPa = 1e6;
constexpr double kDissipation = 3.0;  // 1/(m/s)
constexpr double kThicknessM = 0.05;
constexpr double kTableFriction = 0.8;
// Viscous damping on every mobility: only for settling, so round objects stop rolling soon.
constexpr double kGlobalDamping = 0.04;

SimTK::ContactMaterial material(double mu) { return SimTK::ContactMaterial(kStiffnessPa, kDissipation, mu, 0.8 * mu, 0.0); }

}  // namespace

double settle_objects(std::vector<SceneObject>& objects, const Table& table, const SettleOptions& o) {
  if (objects.empty()) return 0.0;
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  SimTK::ContactTrackerSubsystem tracker(system);
  SimTK::CompliantContactSubsystem contact(system, tracker);
  contact.setTransitionVelocity(0.01);
  SimTK::Force::Gravity(forces, matter, -SimTK::ZAxis, 9.81);
  SimTK::Force::GlobalDamper(forces, matter, kGlobalDamping);

  // Half-spaces occupy local x > 0 with the surface at x = 0: turn local x into the solid side.
  SimTK::Body& ground = matter.updGround().updBody();
  const SimTK::ContactSurface table_surface(SimTK::ContactGeometry::HalfSpace(), material(kTableFriction), kThicknessM);
  ground.addContactSurface(SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0, 0, table.top_z_m)),
                           table_surface);
  if (o.walls) {
    const SimTK::ContactSurface wall(SimTK::ContactGeometry::HalfSpace(), material(0.3), kThicknessM);
    ground.addContactSurface(SimTK::Transform(SimTK::Rotation(), SimTK::Vec3(o.wall_max_xy.x(), 0, 0)), wall);
    ground.addContactSurface(SimTK::Transform(SimTK::Rotation(SimTK::Pi, SimTK::ZAxis), SimTK::Vec3(o.wall_min_xy.x(), 0, 0)), wall);
    ground.addContactSurface(SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::ZAxis), SimTK::Vec3(0, o.wall_max_xy.y(), 0)), wall);
    ground.addContactSurface(SimTK::Transform(SimTK::Rotation(-SimTK::Pi / 2, SimTK::ZAxis), SimTK::Vec3(0, o.wall_min_xy.y(), 0)), wall);
  }

  std::vector<SimTK::MobilizedBody::Free> bodies;
  bodies.reserve(objects.size());
  for (const SceneObject& obj : objects) {
    const ObjectModel& m = obj.model;
    SimTK::Mat33 I;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) I(r, c) = 0.5 * (m.inertia_com_kgm2(r, c) + m.inertia_com_kgm2(c, r));
    const SimTK::Vec3 com(m.com_m.x(), m.com_m.y(), m.com_m.z());
    SimTK::Body::Rigid body(SimTK::MassProperties(m.mass_kg, com, SimTK::Inertia(I).shiftFromMassCenter(-com, m.mass_kg)));
    for (const auto& part : m.parts) {
      const SimTK::ContactGeometry::TriangleMesh geo(robot::to_polygonal_mesh(part));
      body.addContactSurface(SimTK::Transform(), SimTK::ContactSurface(geo, material(m.friction), kThicknessM));
    }
    bodies.emplace_back(matter.updGround(), SimTK::Transform(), body, SimTK::Transform());
  }

  SimTK::State state = system.realizeTopology();
  system.realizeModel(state);
  for (size_t i = 0; i < objects.size(); ++i) bodies[i].setQToFitTransform(state, robot::to_simtk(objects[i].world_T_object));

  // CPodes (implicit BDF) copes with stiff contact; no interpolation and a capped step so that the
  // rest checks below see real states (platform-notes: Simbody 3.7).
  // Accuracy 1e-2 is enough for resting poses and about twice as fast as 1e-3 here (measured:
  // RK-Merson and semi-explicit Euler were no faster on 10-object piles).
  SimTK::CPodesIntegrator integ(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
  integ.setAccuracy(1e-2);
  integ.setAllowInterpolation(false);
  integ.setMaximumStepSize(0.01);
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(state);
  constexpr double kCheckS = 0.05;
  double t = 0.0;
  while (t < o.max_time_s - 1e-12) {
    t = std::min(o.max_time_s, t + kCheckS);
    ts.stepTo(t);
    if (t < o.min_time_s) continue;
    const SimTK::State& s = integ.getState();
    bool at_rest = true;
    for (size_t i = 0; i < bodies.size(); ++i) {
      // Fastest surface point: stiff mesh contacts keep some objects jittering at ~0.1 rad/s.
      const SimTK::SpatialVec& V = bodies[i].getBodyVelocity(s);
      if (V[1].norm() + V[0].norm() * objects[i].model.bounding_radius_m > o.rest_speed_mps) {
        at_rest = false;
        break;
      }
    }
    if (at_rest) break;
  }
  const SimTK::State& s = integ.getState();
  for (size_t i = 0; i < objects.size(); ++i) objects[i].world_T_object = robot::from_simtk(bodies[i].getBodyTransform(s));
  return s.getTime();
}

}  // namespace agdds::arm_sim
