#include "agdds/msg_convert/convert.hpp"

namespace agdds::msg_convert {

geometry::Pose to_pose(const msg::Pose& m) {
  const Eigen::Quaterniond q(m.orientation().w(), m.orientation().x(), m.orientation().y(), m.orientation().z());
  return geometry::make_pose(to_eigen(m.position()), q);
}

msg::Pose to_msg(const geometry::Pose& p) {
  msg::Pose m;
  m.position(to_msg(Eigen::Vector3d(p.translation())));
  const Eigen::Quaterniond q(p.linear());
  m.orientation().w(q.w());
  m.orientation().x(q.x());
  m.orientation().y(q.y());
  m.orientation().z(q.z());
  return m;
}

Eigen::Vector3d to_eigen(const msg::Vector3& v) { return {v.x(), v.y(), v.z()}; }

msg::Vector3 to_msg(const Eigen::Vector3d& v) {
  msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

camera::PinholeCamera to_camera(const msg::CameraIntrinsics& m) {
  camera::PinholeCamera c;
  c.width = static_cast<int>(m.width());
  c.height = static_cast<int>(m.height());
  c.fx = m.fx();
  c.fy = m.fy();
  c.cx = m.cx();
  c.cy = m.cy();
  c.near_m = m.near_m();
  c.far_m = m.far_m();
  return c;
}

msg::CameraIntrinsics to_msg(const camera::PinholeCamera& c) {
  msg::CameraIntrinsics m;
  m.width(static_cast<uint32_t>(c.width));
  m.height(static_cast<uint32_t>(c.height));
  m.fx(c.fx);
  m.fy(c.fy);
  m.cx(c.cx);
  m.cy(c.cy);
  m.near_m(c.near_m);
  m.far_m(c.far_m);
  return m;
}

}  // namespace agdds::msg_convert
