#include "agdds/msg_convert/validate.hpp"

#include <cmath>
#include <sstream>

#include "agdds/geometry/se3.hpp"
#include "agdds/msg_convert/convert.hpp"

namespace agdds::msg_convert {

std::string validate_pose(const msg::Pose& pose) {
  const auto& p = pose.position();
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) return "pose position is not finite";
  const auto& q = pose.orientation();
  if (!geometry::is_valid_unit_quaternion(q.w(), q.x(), q.y(), q.z())) {
    std::ostringstream s;
    s << "pose orientation is not a finite unit quaternion (w=" << q.w() << " x=" << q.x() << " y=" << q.y()
      << " z=" << q.z() << ")";
    return s.str();
  }
  return "";
}

std::string validate_intrinsics(const msg::CameraIntrinsics& k) {
  const std::string why = to_camera(k).validate();
  if (!why.empty()) return "intrinsics: " + why;
  if (static_cast<uint64_t>(k.width()) * k.height() > MAX_IMAGE_PIXELS)
    return "intrinsics: " + std::to_string(k.width()) + "x" + std::to_string(k.height()) + " exceeds " +
           std::to_string(MAX_IMAGE_PIXELS) + " pixels";
  return "";
}

std::string validate_rgbd_frame(const msg::RgbdFrame& f) {
  if (std::string why = validate_intrinsics(f.intrinsics()); !why.empty()) return why;
  if (std::string why = validate_pose(f.camera_pose()); !why.empty()) return "camera_" + why;
  const size_t w = f.intrinsics().width(), h = f.intrinsics().height(), n = w * h;
  auto size_error = [&](const char* name, size_t got, size_t want) {
    std::ostringstream s;
    s << name << " has " << got << " values, expected " << want << " (" << w << "x" << h << ")";
    return s.str();
  };
  if (f.rgb().size() != 3 * n) return size_error("rgb", f.rgb().size(), 3 * n);
  if (f.depth_m().size() != n) return size_error("depth_m", f.depth_m().size(), n);
  if (f.target_mask().size() != n) return size_error("target_mask", f.target_mask().size(), n);
  if (!f.instance_ids().empty() && f.instance_ids().size() != n)
    return size_error("instance_ids", f.instance_ids().size(), n);
  size_t valid = 0;
  for (size_t i = 0; i < n; ++i) {
    const float d = f.depth_m()[i];
    if (!std::isfinite(d) || d < 0.f) {
      std::ostringstream s;
      s << "depth_m[" << i << "] = " << d << " (row " << i / w << ", col " << i % w << ") is not finite and >= 0";
      return s.str();
    }
    valid += d > 0.f;
    if (f.target_mask()[i] > 1) return "target_mask values must be 0 or 1, found " + std::to_string(f.target_mask()[i]);
  }
  if (valid == 0) return "depth_m has no valid (non-zero) pixel";
  return "";
}

}  // namespace agdds::msg_convert
