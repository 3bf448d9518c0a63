#include "scene_settling.hpp"

#include "agdds/arm_sim/scene_generation.hpp"
#include "contact_model.hpp"

namespace agdds::arm_sim {
namespace {

// Viscous damping on every mobility: only for settling, so round objects stop rolling soon.
constexpr double kGlobalDamping = 0.04;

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

  add_table_surface(matter, table);
  SimTK::Body& ground = matter.updGround().updBody();
  if (o.walls) {
    const SimTK::ContactSurface wall(SimTK::ContactGeometry::HalfSpace(), contact_material(0.3), kContactThicknessM);
    ground.addContactSurface(SimTK::Transform(SimTK::Rotation(), SimTK::Vec3(o.wall_max_xy.x(), 0, 0)), wall);
    ground.addContactSurface(SimTK::Transform(SimTK::Rotation(SimTK::Pi, SimTK::ZAxis), SimTK::Vec3(o.wall_min_xy.x(), 0, 0)), wall);
    ground.addContactSurface(SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::ZAxis), SimTK::Vec3(0, o.wall_max_xy.y(), 0)), wall);
    ground.addContactSurface(SimTK::Transform(SimTK::Rotation(-SimTK::Pi / 2, SimTK::ZAxis), SimTK::Vec3(0, o.wall_min_xy.y(), 0)), wall);
  }

  std::vector<SimTK::MobilizedBody::Free> bodies;
  bodies.reserve(objects.size());
  for (const SceneObject& obj : objects) bodies.push_back(add_object_body(matter, obj.model));

  SimTK::State state = system.realizeTopology();
  system.realizeModel(state);
  for (size_t i = 0; i < objects.size(); ++i) bodies[i].setQToFitTransform(state, robot::to_simtk(objects[i].world_T_object));

  // CPodes (implicit BDF) copes with stiff contact; no interpolation and a capped step so that the
  // rest checks below see real states (docs/arm_sim.md, Simbody 3.7 facts).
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
    if (o.cancelled && o.cancelled()) throw SceneCancelled();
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
