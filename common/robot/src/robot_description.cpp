#include "agdds/robot/robot_description.hpp"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <deque>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace agdds::robot {
namespace {

Pose to_pose(const urdf::Pose& p) {
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  return geometry::make_pose(Eigen::Vector3d(p.position.x, p.position.y, p.position.z), q);
}

Shape to_shape(const urdf::Geometry& g, const urdf::Pose& origin, const std::string& where) {
  Shape s;
  s.link_T_shape = to_pose(origin);
  switch (g.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(g);
      s.kind = Shape::Kind::kBox;
      s.size_m = {b.dim.x, b.dim.y, b.dim.z};
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      s.kind = Shape::Kind::kCylinder;
      s.size_m = {c.radius, c.length, 0.0};
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sp = static_cast<const urdf::Sphere&>(g);
      s.kind = Shape::Kind::kSphere;
      s.size_m = {sp.radius, 0.0, 0.0};
      break;
    }
    default:
      // Mesh files would need an asset pipeline; the project's models use primitives only.
      throw std::runtime_error("URDF " + where + ": mesh geometry is not supported, use primitives");
  }
  if (!(s.size_m.minCoeff() >= 0.0) || s.size_m.maxCoeff() <= 0.0)
    throw std::runtime_error("URDF " + where + ": shape has non-positive size");
  return s;
}

JointType to_joint_type(int t, const std::string& name) {
  switch (t) {
    case urdf::Joint::REVOLUTE: return JointType::kRevolute;
    case urdf::Joint::CONTINUOUS: return JointType::kContinuous;
    case urdf::Joint::PRISMATIC: return JointType::kPrismatic;
    case urdf::Joint::FIXED: return JointType::kFixed;
    default: throw std::runtime_error("URDF joint '" + name + "': only revolute, continuous, prismatic and fixed are supported");
  }
}

RobotDescription convert(const urdf::ModelInterface& model) {
  const urdf::LinkConstSharedPtr root = model.getRoot();
  if (!root) throw std::runtime_error("URDF has no root link");
  RobotDescription d;
  d.name = model.getName();
  std::map<std::string, int> link_of;
  std::deque<urdf::LinkConstSharedPtr> queue{root};
  while (!queue.empty()) {
    const urdf::LinkConstSharedPtr l = queue.front();
    queue.pop_front();
    LinkDescription ld;
    ld.name = l->name;
    if (l->inertial) {
      const urdf::Inertial& in = *l->inertial;
      if (!(in.mass >= 0.0)) throw std::runtime_error("URDF link '" + l->name + "': negative mass");
      ld.mass_kg = in.mass;
      const Pose link_T_inertial = to_pose(in.origin);
      ld.com_m = link_T_inertial.translation();
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      // URDF gives the inertia in the inertial frame; re-express it in link axes.
      const Eigen::Matrix3d R = link_T_inertial.linear();
      ld.inertia_com_kgm2 = R * I * R.transpose();
    }
    for (const auto& c : l->collision_array)
      if (c && c->geometry) ld.collisions.push_back(to_shape(*c->geometry, c->origin, "link '" + l->name + "' collision"));
    for (const auto& v : l->visual_array) {
      if (!v || !v->geometry) continue;
      Shape s = to_shape(*v->geometry, v->origin, "link '" + l->name + "' visual");
      if (v->material) s.rgba = {v->material->color.r, v->material->color.g, v->material->color.b, v->material->color.a};
      ld.visuals.push_back(s);
    }
    const int index = static_cast<int>(d.links.size());
    link_of[l->name] = index;
    if (l->parent_joint) {
      const urdf::Joint& j = *l->parent_joint;
      JointDescription jd;
      jd.name = j.name;
      jd.type = to_joint_type(j.type, j.name);
      jd.parent_link = link_of.at(j.parent_link_name);  // breadth-first: parent already seen
      jd.child_link = index;
      jd.parent_T_joint = to_pose(j.parent_to_joint_origin_transform);
      if (jd.moves()) {
        const Eigen::Vector3d a(j.axis.x, j.axis.y, j.axis.z);
        if (!(a.norm() > 1e-9)) throw std::runtime_error("URDF joint '" + j.name + "': zero axis");
        jd.axis = a.normalized();
      }
      constexpr double kInf = std::numeric_limits<double>::infinity();
      if (jd.type == JointType::kContinuous) {
        jd.lower = -kInf;
        jd.upper = kInf;
      } else if (jd.moves()) {
        if (!j.limits) throw std::runtime_error("URDF joint '" + j.name + "': revolute/prismatic joint without <limit>");
        jd.lower = j.limits->lower;
        jd.upper = j.limits->upper;
        if (!(jd.lower <= jd.upper)) throw std::runtime_error("URDF joint '" + j.name + "': lower limit above upper");
      }
      if (j.limits) {
        jd.effort = j.limits->effort;
        jd.velocity = j.limits->velocity;
      }
      if (j.dynamics) jd.damping = j.dynamics->damping;
      ld.parent_joint = static_cast<int>(d.joints.size());
      d.joints.push_back(jd);
    }
    d.links.push_back(std::move(ld));
    for (const auto& child : l->child_links) queue.push_back(child);
  }
  return d;
}

}  // namespace

int RobotDescription::link_index(const std::string& n) const {
  for (size_t i = 0; i < links.size(); ++i)
    if (links[i].name == n) return static_cast<int>(i);
  throw std::out_of_range("robot '" + name + "' has no link '" + n + "'");
}

int RobotDescription::joint_index(const std::string& n) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == n) return static_cast<int>(i);
  throw std::out_of_range("robot '" + name + "' has no joint '" + n + "'");
}

double RobotDescription::total_mass_kg() const {
  double m = 0.0;
  for (const auto& l : links) m += l.mass_kg;
  return m;
}

std::vector<int> RobotDescription::subtree_links(int link) const {
  if (link < 0 || link >= static_cast<int>(links.size())) throw std::out_of_range("subtree_links: bad link index");
  std::vector<int> out{link};
  std::vector<bool> in(links.size(), false);
  in[link] = true;
  // Breadth-first order of links[] means children come after parents: one pass suffices.
  for (size_t i = 0; i < links.size(); ++i) {
    const int pj = links[i].parent_joint;
    if (pj >= 0 && in[joints[pj].parent_link] && !in[i]) {
      in[i] = true;
      out.push_back(static_cast<int>(i));
    }
  }
  return out;
}

RobotDescription parse_urdf_string(const std::string& xml) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw std::runtime_error("URDF could not be parsed (see urdfdom's console message)");
  return convert(*model);
}

RobotDescription parse_urdf_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open URDF file '" + path + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return parse_urdf_string(ss.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace agdds::robot
