#pragma once
// Pictures of the grasp model's output: gripper wireframes (the boxes of common/grasp/gripper.hpp)
// projected into a camera image and coloured by p_S with a colour bar, and reliability diagrams.
// OpenCV stays inside grasp_drawing.cpp; images are image_io::RgbImage (write with image_io::write_png).

#include <string>
#include <vector>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/image_io/image_io.hpp"
#include "agdds/grasp_eval/grasp_eval_metrics.hpp"

namespace agdds::grasp_eval {

/// 3-D line segments (world frame) of the gripper at world_T_tcp with the fingers `opening_m` apart
/// (inner faces at x = +-opening/2, at most the full stroke): palm box and both finger boxes,
/// 12 edges each, then the approach axis from the palm to the tcp.
std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> gripper_wireframe_world(const geometry::Pose& world_T_tcp,
                                                                                  double opening_m);

/// The colour of p in [0, 1] (clamped) on the picture's scale: red (0) - yellow (0.5) - green (1).
Eigen::Vector3i p_success_colour(double p);

struct GraspDrawing {
  geometry::Pose world_T_tcp = geometry::Pose::Identity();
  double opening_m = 0.08;
  double p_success = 0.0;
};

/// `background` (camera.width x camera.height) with every grasp drawn as a wireframe (lowest p_S
/// first, so the best lie on top), segments clipped at 1 cm in front of the camera, and a colour
/// bar with the p_S scale and `caption` added on the right. Precondition: background matches the
/// camera's size (std::invalid_argument).
image_io::RgbImage draw_grasps(const image_io::RgbImage& background, const camera::PinholeCamera& camera,
                               const geometry::Pose& world_T_camera, std::vector<GraspDrawing> grasps,
                               const std::string& caption);

/// A reliability diagram: per bin the success rate (bar) against the bin's range, the diagonal, the
/// bin counts, and the title with n and the ECE. `size_px` square.
image_io::RgbImage draw_reliability_diagram(const Calibration& calibration, const std::string& title, int size_px = 360);

}  // namespace agdds::grasp_eval
