#include "agdds/grasp/gripper.hpp"

#include <stdexcept>
#include <vector>

namespace agdds::grasp {

Pose make_tcp_frame(const Eigen::Vector3d& position, const Eigen::Vector3d& approach, const Eigen::Vector3d& closing_hint) {
  if (!(approach.norm() > 1e-12)) throw std::invalid_argument("make_tcp_frame: approach must be non-zero");
  const Eigen::Vector3d z = approach.normalized();
  const Eigen::Vector3d x_raw = closing_hint - closing_hint.dot(z) * z;
  if (!(x_raw.norm() > 1e-9 * std::max(1.0, closing_hint.norm())))
    throw std::invalid_argument("make_tcp_frame: closing_hint is parallel to the approach axis");
  Pose g = Pose::Identity();
  g.linear().col(0) = x_raw.normalized();
  g.linear().col(2) = z;
  g.linear().col(1) = z.cross(g.linear().col(0));
  g.translation() = position;
  return g;
}

const Eigen::Matrix3Xd& gripper_query_points_tcp() {
  static const Eigen::Matrix3Xd points = [] {
    using G = PandaLikeGripper;
    std::vector<Eigen::Vector3d> p;
    const double palm_front_z = G::kFingerBaseZM;  // the palm's front face is where the fingers start
    for (double x : {-0.07, -0.03, 0.0, 0.03, 0.07}) p.emplace_back(x, 0.0, palm_front_z);
    const double palm_back_z = G::kPalmCentreZM - 0.25 * G::kPalmSizeZM;
    for (double x : {-0.08, 0.0, 0.08}) p.emplace_back(x, 0.0, palm_back_z);
    const double inner_x = G::kFingerStrokeM, outer_x = G::kFingerStrokeM + G::kFingerThicknessM;
    for (double side : {1.0, -1.0}) {
      for (double f : {0.1, 0.4, 0.7, 0.95}) {  // fraction of the finger length from its base
        const double z = G::kFingerBaseZM + f * G::kFingerLengthM;
        for (double y : {-0.4 * G::kFingerWidthM, 0.4 * G::kFingerWidthM}) p.emplace_back(side * inner_x, y, z);
      }
      for (double f : {0.3, 0.8}) p.emplace_back(side * outer_x, 0.0, G::kFingerBaseZM + f * G::kFingerLengthM);
    }
    p.emplace_back(0.0, 0.0, 0.0);
    p.emplace_back(0.0, 0.0, -0.02);
    Eigen::Matrix3Xd m(3, static_cast<Eigen::Index>(p.size()));
    for (size_t i = 0; i < p.size(); ++i) m.col(static_cast<Eigen::Index>(i)) = p[i];
    return m;
  }();
  return points;
}

}  // namespace agdds::grasp
