#pragma once
// CPU RGB-D rendering of triangle meshes: z-buffered rasterisation through the project's pinhole
// camera, flat Lambert shading, depth in metres along the optical axis, instance ids per pixel.

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/frames/rgbd_frame.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/robot/triangle_mesh.hpp"

namespace agdds::arm_sim {

using geometry::Pose;

/// Instance ids in RgbdFrame::instance.
constexpr std::uint16_t kInstanceNone = 0;
constexpr std::uint16_t kInstanceTable = 1;
constexpr std::uint16_t kInstanceRobot = frames::kRobotInstanceId;
constexpr std::uint16_t kInstanceFirstObject = 10;  ///< object id k renders as 10 + k

struct RenderItem {
  const robot::TriangleMesh* mesh = nullptr;  ///< not owned; must outlive the render call
  Pose world_T_mesh = Pose::Identity();
  Eigen::Vector3f rgb{0.7f, 0.7f, 0.7f};  ///< albedo in [0, 1]
  std::uint16_t instance = kInstanceNone;
};

using frames::RgbdFrame;  // the 8-bit frame the renderer produces (common/frames)

/// Depth noise: zero-mean Gaussian with standard deviation std_at_1m_m * z^2 (stereo-like).
struct DepthNoise {
  double std_at_1m_m = 0.0;  ///< 0 disables noise
  std::uint32_t seed = 0;
};

/// Renders `items` seen from world_T_camera (optical frame: x right, y down, z forward).
/// Triangles are clipped at camera.near_m; points beyond camera.far_m give no return. Back faces
/// are culled, so meshes must be closed with outward winding. Throws std::invalid_argument when
/// the camera is invalid or an item has no mesh.
RgbdFrame render_rgbd(const std::vector<RenderItem>& items, const camera::PinholeCamera& camera,
                      const Pose& world_T_camera, std::uint16_t target_instance, const DepthNoise& noise = {});

}  // namespace agdds::arm_sim
