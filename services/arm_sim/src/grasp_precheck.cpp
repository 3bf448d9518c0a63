#include "agdds/arm_sim/grasp_precheck.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <utility>

#include "agdds/robot/triangle_mesh.hpp"

namespace agdds::arm_sim {

std::vector<Pose> hand_link_poses(const robot::RobotDescription& robot, int hand_link, double finger_q_m) {
  std::vector<Pose> hand_T_link(robot.links.size(), Pose::Identity());
  for (int l : robot.subtree_links(hand_link)) {
    if (l == hand_link) continue;
    const auto& j = robot.joints[robot.links[l].parent_joint];
    Pose T = hand_T_link[j.parent_link] * j.parent_T_joint;
    if (j.type == robot::JointType::kPrismatic) T.translate(std::min(j.upper, finger_q_m) * j.axis);
    hand_T_link[l] = T;
  }
  return hand_T_link;
}

namespace {

// How deep p (shape frame) lies inside the shape: distance to its surface when inside, <= 0 outside.
double depth_inside(const robot::Shape& s, const Eigen::Vector3d& p) {
  switch (s.kind) {
    case robot::Shape::Kind::kBox: {
      const Eigen::Vector3d d = 0.5 * s.size_m - p.cwiseAbs();
      return d.minCoeff();
    }
    case robot::Shape::Kind::kCylinder:
      return std::min(s.size_m.x() - p.head<2>().norm(), 0.5 * s.size_m.y() - std::abs(p.z()));
    case robot::Shape::Kind::kSphere:
      return s.size_m.x() - p.norm();
  }
  return 0;
}

double bounding_radius(const robot::Shape& s) {
  switch (s.kind) {
    case robot::Shape::Kind::kBox: return 0.5 * s.size_m.norm();
    case robot::Shape::Kind::kCylinder: return std::hypot(s.size_m.x(), 0.5 * s.size_m.y());
    case robot::Shape::Kind::kSphere: return s.size_m.x();
  }
  return 0;
}

}  // namespace

HandClearanceCheck::HandClearanceCheck(const Scene& scene, const robot::RobotDescription& robot,
                                       const GraspTrialOptions& options, double sample_spacing_m, double tolerance_m)
    : robot_(robot), options_(options), tolerance_m_(tolerance_m), table_z_m_(scene.table.top_z_m) {
  hand_ = robot.link_index(options.hand_link);
  Pose hand_T_tcp = Pose::Identity();
  for (int l = robot.link_index(options.tcp_link); l != hand_; l = robot.joints[robot.links[l].parent_joint].parent_link) {
    if (robot.links[l].parent_joint < 0) throw std::out_of_range(options.tcp_link + " is not below " + options.hand_link);
    hand_T_tcp = robot.joints[robot.links[l].parent_joint].parent_T_joint * hand_T_tcp;
  }
  tcp_T_hand_ = hand_T_tcp.inverse(Eigen::Isometry);
  for (const SceneObject& o : scene.objects)
    objects_.push_back(robot::Obstacle::from_mesh(o.id, o.model.render_mesh, o.world_T_object, sample_spacing_m));
}

std::string HandClearanceCheck::check(const GraspCandidate& grasp) const {
  if (!grasp.world_T_tcp.matrix().allFinite()) throw std::invalid_argument("grasp pose is not finite");
  if (!(grasp.opening_m > 0)) throw std::invalid_argument("grasp opening must be positive");
  const std::vector<Pose> hand_T_link = hand_link_poses(robot_, hand_, grasp.finger_q_m());
  Pose pregrasp = grasp.world_T_tcp;
  pregrasp.translation() -= options_.pregrasp_m * grasp.world_T_tcp.linear().col(2);
  const std::pair<const char*, Pose> poses[] = {{"pregrasp", pregrasp}, {"grasp pose", grasp.world_T_tcp}};
  char buf[160];
  for (const auto& [name, world_T_tcp] : poses) {
    const Pose world_T_hand = world_T_tcp * tcp_T_hand_;
    for (int l : robot_.subtree_links(hand_)) {
      for (const robot::Shape& shape : robot_.links[l].collisions) {
        const Pose world_T_shape = world_T_hand * hand_T_link[l] * shape.link_T_shape;
        double lowest = 1e9;
        for (const auto& v : robot::make_shape_mesh(shape).vertices) lowest = std::min(lowest, (world_T_shape * v).z());
        if (lowest < table_z_m_ - tolerance_m_) {
          std::snprintf(buf, sizeof(buf), "at the %s %s is %.1f mm below the table top", name, robot_.links[l].name.c_str(),
                        1e3 * (table_z_m_ - lowest));
          return buf;
        }
        const Pose shape_T_world = world_T_shape.inverse(Eigen::Isometry);
        const double reach = bounding_radius(shape);
        double deepest = tolerance_m_;
        int deepest_id = -1;
        for (const robot::Obstacle& ob : objects_) {
          if ((ob.centre - world_T_shape.translation()).norm() > ob.radius_m + reach) continue;
          for (const Eigen::Vector3d& p : ob.points) {
            const double d = depth_inside(shape, shape_T_world * p);
            if (d > deepest) deepest = d, deepest_id = ob.id;
          }
        }
        if (deepest_id >= 0) {
          std::snprintf(buf, sizeof(buf), "at the %s %s is %.1f mm inside object %d", name, robot_.links[l].name.c_str(),
                        1e3 * deepest, deepest_id);
          return buf;
        }
      }
    }
  }
  return "";
}

GraspLabel label_checked_grasp(const Scene& scene, const robot::RobotDescription& robot, const GraspTrialOptions& trial,
                               const GraspCandidate& grasp, std::string blocked) {
  GraspLabel label;
  label.blocked = std::move(blocked);
  if (!label.blocked.empty()) return label;
  label.trial = run_floating_grasp_trial(scene, robot, grasp, trial);
  label.outcome = label.trial->outcome;
  return label;
}

}  // namespace agdds::arm_sim
