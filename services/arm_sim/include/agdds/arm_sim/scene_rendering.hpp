#pragma once
// Renders a Scene (objects, table, optionally the robot) with render_rgbd.

#include <memory>
#include <string>
#include <vector>

#include "agdds/arm_sim/rgbd_renderer.hpp"
#include "agdds/arm_sim/scene.hpp"
#include "agdds/robot/robot_model.hpp"

namespace agdds::arm_sim {

/// Render meshes of a robot's visual shapes, built once, posed by forward kinematics.
class RobotAppearance {
 public:
  /// Keeps a reference to `model`, which must outlive this object.
  explicit RobotAppearance(const robot::RobotModel& model);
  /// Items for configuration q with the robot base at world_T_base (precondition: q.size() == dof).
  std::vector<RenderItem> items(const Eigen::VectorXd& q, const Pose& world_T_base = Pose::Identity()) const;

 private:
  const robot::RobotModel* model_;
  struct Part {
    int link;
    robot::TriangleMesh mesh;  // in the link frame
    Eigen::Vector3f rgb;
  };
  std::vector<Part> parts_;
};

/// Render meshes of a hand subtree alone (the floating gripper of grasp trials), posed by the
/// hand's world pose and the positions of its moving joints.
class HandAppearance {
 public:
  /// Throws std::out_of_range when the description has no such link.
  HandAppearance(const robot::RobotDescription& robot, const std::string& hand_link);
  /// joint_q: one value per moving joint of the subtree, in breadth-first order (missing = 0).
  std::vector<RenderItem> items(const Pose& world_T_hand, const std::vector<double>& joint_q) const;

 private:
  struct Part {
    int link;
    robot::TriangleMesh mesh;  // in the link frame
    Eigen::Vector3f rgb;
  };
  const robot::RobotDescription* robot_;
  int hand_;
  std::vector<int> links_;  // subtree, breadth-first
  std::vector<Part> parts_;
};

struct SceneRenderOptions {
  bool draw_table = true;
  const RobotAppearance* robot = nullptr;  ///< not owned; null = no robot in the picture
  Eigen::VectorXd robot_q;                 ///< required when robot is set
  Pose world_T_robot_base = Pose::Identity();
  std::vector<RenderItem> extra_items;     ///< drawn as well (e.g. a floating hand)
  DepthNoise noise;
  /// Opacity of the robot and the extra items in the RGB image, in (0, 1]. Below 1 they are drawn
  /// translucent with a dark outline, so what they hide (the target between the fingers, the
  /// objects under the palm) shows through: for pictures of grasps. Depth, instance ids and the
  /// target mask stay those of the opaque scene.
  float robot_opacity = 1.0f;
};

/// Per-object colour used by render_scene (a fixed palette indexed by object id).
Eigen::Vector3f object_colour(int object_id);

/// Renders the scene; the target mask marks scene.target_id.
RgbdFrame render_scene(const Scene& scene, const camera::PinholeCamera& camera, const Pose& world_T_camera,
                       const SceneRenderOptions& options = {});

}  // namespace agdds::arm_sim
