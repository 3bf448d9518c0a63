#include "agdds/robot/simbody_robot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agdds/robot/triangle_mesh.hpp"

namespace agdds::robot {

SimTK::Transform to_simtk(const Pose& T) {
  const Eigen::Matrix3d& R = T.linear();
  SimTK::Mat33 m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = R(r, c);
  const Eigen::Vector3d p = T.translation();
  // Re-orthonormalise: Eigen's rotation may carry round-off that Simbody would assert on.
  return SimTK::Transform(SimTK::Rotation(m), SimTK::Vec3(p.x(), p.y(), p.z()));
}

Pose from_simtk(const SimTK::Transform& T) {
  Pose out = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = T.R().asMat33()(r, c);
    out.translation()[r] = T.p()[r];
  }
  return out;
}

SimTK::PolygonalMesh to_polygonal_mesh(const TriangleMesh& mesh) {
  SimTK::PolygonalMesh pm;
  for (const auto& v : mesh.vertices) pm.addVertex(SimTK::Vec3(v.x(), v.y(), v.z()));
  for (const auto& t : mesh.triangles) {
    SimTK::Array_<int> face(3);
    face[0] = t[0];
    face[1] = t[1];
    face[2] = t[2];
    pm.addFace(face);
  }
  return pm;
}

namespace {

SimTK::MassProperties mass_properties(const LinkDescription& l) {
  if (l.mass_kg <= 0.0) return SimTK::MassProperties(0.0, SimTK::Vec3(0), SimTK::Inertia(0));
  SimTK::Mat33 I;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) I(r, c) = 0.5 * (l.inertia_com_kgm2(r, c) + l.inertia_com_kgm2(c, r));
  const SimTK::Vec3 com(l.com_m.x(), l.com_m.y(), l.com_m.z());
  // Simbody wants the inertia about the body origin: shift from the centre of mass to -com.
  const SimTK::Inertia I_com(I);
  return SimTK::MassProperties(l.mass_kg, com, I_com.shiftFromMassCenter(-com, l.mass_kg));
}

bool wants_contact(const SimbodyRobotOptions& o, const std::string& link) {
  if (!o.add_contact) return false;
  return o.contact_links.empty() || std::find(o.contact_links.begin(), o.contact_links.end(), link) != o.contact_links.end();
}

void add_contact_surfaces(SimTK::Body::Rigid& body, const LinkDescription& l, const SimbodyRobotOptions& o,
                          SimTK::ContactCliqueId clique) {
  for (const Shape& s : l.collisions) {
    const SimTK::Transform X_BS = to_simtk(s.link_T_shape);
    if (s.kind == Shape::Kind::kSphere) {
      body.addContactSurface(X_BS, SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(s.size_m[0]), o.contact_material)
                                       .joinClique(clique));
    } else {
      // Simbody 3.7 has no box-box or cylinder contact: everything else is an elastic-foundation mesh.
      const TriangleMesh mesh = s.kind == Shape::Kind::kBox && o.contact_box_divisions > 0
                                    ? make_box_mesh(s.size_m, o.contact_box_divisions)
                                    : make_shape_mesh(s);
      const SimTK::ContactGeometry::TriangleMesh geo(to_polygonal_mesh(mesh));
      body.addContactSurface(X_BS, SimTK::ContactSurface(geo, o.contact_material, o.contact_thickness_m).joinClique(clique));
    }
  }
}

}  // namespace

SimbodyRobot add_robot_to_system(const RobotDescription& robot, SimTK::SimbodyMatterSubsystem& matter,
                                 SimTK::GeneralForceSubsystem& forces, const SimbodyRobotOptions& o) {
  if (robot.links.empty()) throw std::invalid_argument("add_robot_to_system: robot has no links");
  const int root = o.root_link.empty() ? 0 : robot.link_index(o.root_link);
  SimbodyRobot out;
  out.link_body.assign(robot.links.size(), SimTK::MobilizedBodyIndex());
  out.joint_body.assign(robot.joints.size(), SimTK::MobilizedBodyIndex());
  out.clique = SimTK::ContactSurface::createNewContactClique();

  for (int li : robot.subtree_links(root)) {
    const LinkDescription& l = robot.links[li];
    SimTK::Body::Rigid body(mass_properties(l));
    if (wants_contact(o, l.name)) add_contact_surfaces(body, l, o, out.clique);
    if (li == root) {
      SimTK::MobilizedBody& ground = matter.updGround();
      if (o.base == SimbodyRobotOptions::Base::kWeld) {
        out.link_body[li] = SimTK::MobilizedBody::Weld(ground, o.ground_T_root, body, SimTK::Transform()).getMobilizedBodyIndex();
      } else {
        out.link_body[li] =
            SimTK::MobilizedBody::Translation(ground, o.ground_T_root, body, SimTK::Transform()).getMobilizedBodyIndex();
      }
      continue;
    }
    const JointDescription& j = robot.joints[l.parent_joint];
    SimTK::MobilizedBody& parent = matter.updMobilizedBody(out.link_body[j.parent_link]);
    const SimTK::Transform X_PJ = to_simtk(j.parent_T_joint);
    const SimTK::UnitVec3 axis(SimTK::Vec3(j.axis.x(), j.axis.y(), j.axis.z()));
    SimTK::MobilizedBodyIndex mbi;
    switch (j.type) {
      case JointType::kFixed:
        mbi = SimTK::MobilizedBody::Weld(parent, X_PJ, body, SimTK::Transform()).getMobilizedBodyIndex();
        break;
      case JointType::kRevolute:
      case JointType::kContinuous: {
        // Pin rotates about its frames' z: turn both frames so that z is the URDF axis.
        const SimTK::Rotation R_JM(axis, SimTK::ZAxis);
        mbi = SimTK::MobilizedBody::Pin(parent, X_PJ * SimTK::Transform(R_JM), body, SimTK::Transform(R_JM))
                  .getMobilizedBodyIndex();
        break;
      }
      case JointType::kPrismatic: {
        // Slider translates along its frames' x.
        const SimTK::Rotation R_JM(axis, SimTK::XAxis);
        mbi = SimTK::MobilizedBody::Slider(parent, X_PJ * SimTK::Transform(R_JM), body, SimTK::Transform(R_JM))
                  .getMobilizedBodyIndex();
        break;
      }
    }
    out.link_body[li] = mbi;
    out.joint_body[l.parent_joint] = mbi;
    if (!j.moves()) continue;
    SimTK::MobilizedBody& mb = matter.updMobilizedBody(mbi);
    if (o.add_joint_limits && std::isfinite(j.lower) && std::isfinite(j.upper))
      SimTK::Force::MobilityLinearStop(forces, mb, SimTK::MobilizerQIndex(0), o.limit_stiffness, o.limit_dissipation, j.lower,
                                       j.upper);
    if (o.add_joint_damping && j.damping > 0.0)
      SimTK::Force::MobilityLinearDamper(forces, mb, SimTK::MobilizerUIndex(0), j.damping);
  }
  return out;
}

}  // namespace agdds::robot
