#include "contact_model.hpp"

namespace agdds::arm_sim {

SimTK::ContactMaterial contact_material(double mu) {
  return SimTK::ContactMaterial(kContactStiffnessPa, kContactDissipation, mu, 0.8 * mu, 0.0);
}

void add_table_surface(SimTK::SimbodyMatterSubsystem& matter, const Table& table) {
  // Half-spaces occupy local x > 0 with the surface at x = 0: turn local x into world -z.
  matter.updGround().updBody().addContactSurface(
      SimTK::Transform(SimTK::Rotation(SimTK::Pi / 2, SimTK::YAxis), SimTK::Vec3(0, 0, table.top_z_m)),
      SimTK::ContactSurface(SimTK::ContactGeometry::HalfSpace(), contact_material(kTableFriction), kContactThicknessM));
}

SimTK::MobilizedBody::Free add_object_body(SimTK::SimbodyMatterSubsystem& matter, const ObjectModel& m) {
  SimTK::Mat33 I;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) I(r, c) = 0.5 * (m.inertia_com_kgm2(r, c) + m.inertia_com_kgm2(c, r));
  const SimTK::Vec3 com(m.com_m.x(), m.com_m.y(), m.com_m.z());
  SimTK::Body::Rigid body(SimTK::MassProperties(m.mass_kg, com, SimTK::Inertia(I).shiftFromMassCenter(-com, m.mass_kg)));
  for (const auto& part : m.parts) {
    const SimTK::ContactGeometry::TriangleMesh geo(robot::to_polygonal_mesh(part));
    body.addContactSurface(SimTK::Transform(), SimTK::ContactSurface(geo, contact_material(m.friction), kContactThicknessM));
  }
  return SimTK::MobilizedBody::Free(matter.updGround(), SimTK::Transform(), body, SimTK::Transform());
}

void add_fixed_object_surfaces(SimTK::SimbodyMatterSubsystem& matter, const SceneObject& object) {
  SimTK::Body& ground = matter.updGround().updBody();
  const SimTK::Transform X = robot::to_simtk(object.world_T_object);
  for (const auto& part : object.model.parts) {
    const SimTK::ContactGeometry::TriangleMesh geo(robot::to_polygonal_mesh(part));
    ground.addContactSurface(X, SimTK::ContactSurface(geo, contact_material(object.model.friction), kContactThicknessM));
  }
}

}  // namespace agdds::arm_sim
