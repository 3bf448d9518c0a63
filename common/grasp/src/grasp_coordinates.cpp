#include "agdds/grasp/grasp_coordinates.hpp"

#include <cmath>
#include <stdexcept>

namespace agdds::grasp {
namespace {
void check_scale(double s, const char* who) {
  if (!(s > 0.0) || !std::isfinite(s))
    throw std::invalid_argument(std::string(who) + ": translation_scale must be finite and > 0");
}
}  // namespace

Vector6d se3_log_scaled(const Pose& g, double translation_scale) {
  check_scale(translation_scale, "se3_log_scaled");
  Vector6d xi = geometry::se3_log(g);
  xi.head<3>() *= translation_scale;
  return xi;
}

Pose se3_exp_scaled(const Vector6d& xi, double translation_scale) {
  check_scale(translation_scale, "se3_exp_scaled");
  Vector6d x = xi;
  x.head<3>() /= translation_scale;
  return geometry::se3_exp(x);
}

Vector6d grasp_log(const Pose& g, double translation_scale) {
  check_scale(translation_scale, "grasp_log");
  Vector6d x;
  x.head<3>() = translation_scale * g.translation();
  x.tail<3>() = geometry::so3_log(g.linear());
  return x;
}

Pose grasp_exp(const Vector6d& x, double translation_scale) {
  check_scale(translation_scale, "grasp_exp");
  Pose g = Pose::Identity();
  g.linear() = geometry::so3_exp(x.tail<3>());
  g.translation() = x.head<3>() / translation_scale;
  return g;
}

Pose apply_grasp_step(const Pose& g, const Vector6d& delta, double translation_scale) {
  check_scale(translation_scale, "apply_grasp_step");
  Pose out = Pose::Identity();
  out.linear() = geometry::so3_exp(delta.tail<3>()) * g.linear();
  out.translation() = g.translation() + delta.head<3>() / translation_scale;
  return out;
}

Vector6d to_scaled_tangent(const Vector6d& gradient_m, double translation_scale) {
  check_scale(translation_scale, "to_scaled_tangent");
  Vector6d out = gradient_m;
  out.head<3>() /= translation_scale;
  return out;
}

}  // namespace agdds::grasp
