#include "agdds/arm_sim/scene_rendering.hpp"

#include <cmath>
#include <stdexcept>

namespace agdds::arm_sim {

RobotAppearance::RobotAppearance(const robot::RobotModel& model) : model_(&model) {
  const auto& links = model.description().links;
  for (size_t l = 0; l < links.size(); ++l) {
    for (const robot::Shape& s : links[l].visuals) {
      Part p{static_cast<int>(l), {}, s.rgba.head<3>().cast<float>()};
      p.mesh.append(robot::make_shape_mesh(s), s.link_T_shape);
      parts_.push_back(std::move(p));
    }
  }
}

std::vector<RenderItem> RobotAppearance::items(const Eigen::VectorXd& q, const Pose& world_T_base) const {
  std::vector<RenderItem> out;
  std::vector<Pose> link_pose(model_->description().links.size());
  std::vector<bool> known(link_pose.size(), false);
  for (const Part& p : parts_) {
    if (!known[p.link]) {
      link_pose[p.link] = world_T_base * model_->link_pose(q, p.link);
      known[p.link] = true;
    }
    out.push_back({&p.mesh, link_pose[p.link], p.rgb, kInstanceRobot});
  }
  return out;
}

HandAppearance::HandAppearance(const robot::RobotDescription& robot, const std::string& hand_link)
    : robot_(&robot), hand_(robot.link_index(hand_link)), links_(robot.subtree_links(hand_)) {
  for (int l : links_)
    for (const robot::Shape& s : robot.links[l].visuals) {
      Part p{l, {}, s.rgba.head<3>().cast<float>()};
      p.mesh.append(robot::make_shape_mesh(s), s.link_T_shape);
      parts_.push_back(std::move(p));
    }
}

std::vector<RenderItem> HandAppearance::items(const Pose& world_T_hand, const std::vector<double>& joint_q) const {
  std::vector<Pose> world_T_link(robot_->links.size(), world_T_hand);
  size_t moving = 0;
  for (int l : links_) {
    if (l == hand_) continue;
    const auto& j = robot_->joints[robot_->links[l].parent_joint];
    Pose T = world_T_link[j.parent_link] * j.parent_T_joint;
    if (j.moves()) {
      const double q = moving < joint_q.size() ? joint_q[moving] : 0.0;
      ++moving;
      if (j.type == robot::JointType::kPrismatic) T.translate(q * j.axis);
      else T.rotate(Eigen::AngleAxisd(q, j.axis));
    }
    world_T_link[l] = T;
  }
  std::vector<RenderItem> out;
  for (const Part& p : parts_) out.push_back({&p.mesh, world_T_link[p.link], p.rgb, kInstanceRobot});
  return out;
}

Eigen::Vector3f object_colour(int id) {
  static const float palette[][3] = {{0.90f, 0.20f, 0.15f}, {0.15f, 0.55f, 0.90f}, {0.95f, 0.75f, 0.10f},
                                     {0.20f, 0.75f, 0.30f}, {0.65f, 0.30f, 0.85f}, {0.95f, 0.50f, 0.10f},
                                     {0.10f, 0.80f, 0.80f}, {0.90f, 0.40f, 0.65f}, {0.55f, 0.40f, 0.25f},
                                     {0.85f, 0.85f, 0.85f}, {0.35f, 0.35f, 0.80f}, {0.60f, 0.80f, 0.20f}};
  const auto& c = palette[static_cast<unsigned>(id) % (sizeof palette / sizeof palette[0])];
  return {c[0], c[1], c[2]};
}

RgbdFrame render_scene(const Scene& scene, const camera::PinholeCamera& camera, const Pose& world_T_camera,
                       const SceneRenderOptions& o) {
  std::vector<RenderItem> items;
  robot::TriangleMesh table_mesh;
  if (o.draw_table) {
    const Table& t = scene.table;
    const Eigen::Vector2d size = t.max_xy_m - t.min_xy_m, mid = 0.5 * (t.max_xy_m + t.min_xy_m);
    // 5 cm cells keep near-plane clipping local when the camera looks over the table edge.
    const int div = std::max(1, static_cast<int>(std::ceil(size.maxCoeff() / 0.05)));
    table_mesh = robot::make_box_mesh(Eigen::Vector3d(size.x(), size.y(), t.thickness_m), div);
    Pose T = Pose::Identity();
    T.translation() = Eigen::Vector3d(mid.x(), mid.y(), t.top_z_m - 0.5 * t.thickness_m);
    items.push_back({&table_mesh, T, Eigen::Vector3f(0.62f, 0.52f, 0.40f), kInstanceTable});
  }
  for (const SceneObject& obj : scene.objects) {
    if (obj.id < 0 || obj.id > 65535 - kInstanceFirstObject) throw std::invalid_argument("render_scene: object id out of range");
    items.push_back({&obj.model.render_mesh, obj.world_T_object, object_colour(obj.id),
                     static_cast<std::uint16_t>(kInstanceFirstObject + obj.id)});
  }
  const size_t scene_items = items.size();  // the table and the objects; the robot and extras follow
  if (o.robot) {
    const std::vector<RenderItem> robot_items = o.robot->items(o.robot_q, o.world_T_robot_base);
    items.insert(items.end(), robot_items.begin(), robot_items.end());
  }
  items.insert(items.end(), o.extra_items.begin(), o.extra_items.end());
  const std::uint16_t target =
      scene.target_id >= 0 ? static_cast<std::uint16_t>(kInstanceFirstObject + scene.target_id) : kInstanceNone;
  RgbdFrame frame = render_rgbd(items, camera, world_T_camera, target, o.noise);
  if (!(o.robot_opacity >= 1.0f) && items.size() > scene_items) {
    if (!(o.robot_opacity > 0.0f)) throw std::invalid_argument("render_scene: robot_opacity must be in (0, 1]");
    items.resize(scene_items);
    const RgbdFrame behind = render_rgbd(items, camera, world_T_camera, target, {});
    const float a = o.robot_opacity;
    const int w = frame.width, h = frame.height;
    auto robot_at = [&](int x, int y) {
      return x >= 0 && y >= 0 && x < w && y < h && frame.instance[static_cast<size_t>(y) * w + x] == kInstanceRobot;
    };
    std::vector<std::uint8_t> rgb = frame.rgb;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!robot_at(x, y)) continue;
        const size_t i = 3 * (static_cast<size_t>(y) * w + x);
        const bool edge = !robot_at(x - 1, y) || !robot_at(x + 1, y) || !robot_at(x, y - 1) || !robot_at(x, y + 1);
        for (int c = 0; c < 3; ++c)
          rgb[i + c] = edge ? 30 : static_cast<std::uint8_t>(std::lround(a * frame.rgb[i + c] + (1 - a) * behind.rgb[i + c]));
      }
    frame.rgb = std::move(rgb);
  }
  return frame;
}

}  // namespace agdds::arm_sim
