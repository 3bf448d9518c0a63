#include "agdds/camera/pinhole_camera.hpp"

#include <cmath>
#include <sstream>

namespace agdds::camera {

PinholeCamera PinholeCamera::from_horizontal_fov(int width, int height, double hfov_rad) {
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * hfov_rad);
  c.cx = 0.5 * width;
  c.cy = 0.5 * height;
  return c;
}

std::string PinholeCamera::validate() const {
  std::ostringstream why;
  if (width <= 0 || height <= 0) why << "image size " << width << "x" << height << " is not positive; ";
  if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0)) why << "focal lengths must be finite and > 0; ";
  if (!(std::isfinite(cx) && std::isfinite(cy))) why << "principal point must be finite; ";
  if (!(std::isfinite(near_m) && std::isfinite(far_m) && near_m > 0 && far_m > near_m))
    why << "need 0 < near_m < far_m; ";
  std::string s = why.str();
  if (!s.empty()) s.resize(s.size() - 2);
  return s;
}

}  // namespace agdds::camera
