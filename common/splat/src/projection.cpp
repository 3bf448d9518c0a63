#include "projection.hpp"

#include <algorithm>
#include <cmath>

namespace agdds::splat::detail {

template <typename Scalar>
CameraView<Scalar> make_camera_view(const camera::PinholeCamera& camera, const geometry::Pose& world_T_camera) {
  CameraView<Scalar> v;
  const Eigen::Matrix3d R = world_T_camera.linear().transpose();
  v.camera_R_world = R.cast<Scalar>();
  v.camera_t_world = (-R * world_T_camera.translation()).cast<Scalar>();
  v.fx = Scalar(camera.fx);
  v.fy = Scalar(camera.fy);
  v.cx = Scalar(camera.cx);
  v.cy = Scalar(camera.cy);
  v.near_m = Scalar(camera.near_m);
  v.lim_x = Scalar(kFovClampFactor * 0.5 * camera.width / camera.fx);
  v.lim_y = Scalar(kFovClampFactor * 0.5 * camera.height / camera.fy);
  v.width = camera.width;
  v.height = camera.height;
  return v;
}

namespace {

template <typename Scalar>
Scalar sigmoid(Scalar x) {
  return Scalar(1) / (Scalar(1) + std::exp(-x));
}

/// Everything the forward computes from the camera-frame point and the scale, shared with the
/// backward so both see the same clamps.
template <typename Scalar>
struct Geometry {
  Eigen::Matrix<Scalar, 3, 1> p;  // camera-frame centre
  Scalar inv_z;
  Scalar u, v;        // clamped x/z, y/z
  bool u_free, v_free;  // false where the clamp is active (then u, v do not depend on x, y, z)
  Scalar k;           // s^2 / z^2
  Scalar a0, b0, c0;  // s^2 J J^T (without the blur)
  Scalar a, b, c;     // 2D covariance
  Scalar det;
};

template <typename Scalar>
Geometry<Scalar> geometry_of(const GaussianMapT<Scalar>& map, int i, const CameraView<Scalar>& cam) {
  Geometry<Scalar> g;
  const Eigen::Matrix<Scalar, 3, 1> mean = map.means.row(i).transpose();
  g.p = cam.camera_R_world * mean + cam.camera_t_world;
  g.inv_z = Scalar(1) / g.p.z();
  const Scalar ux = g.p.x() * g.inv_z, vy = g.p.y() * g.inv_z;
  g.u = std::clamp(ux, -cam.lim_x, cam.lim_x);
  g.v = std::clamp(vy, -cam.lim_y, cam.lim_y);
  g.u_free = g.u == ux;
  g.v_free = g.v == vy;
  const Scalar s2 = std::exp(Scalar(2) * map.log_scales[i]);
  g.k = s2 * g.inv_z * g.inv_z;
  g.a0 = g.k * cam.fx * cam.fx * (Scalar(1) + g.u * g.u);
  g.b0 = g.k * cam.fx * cam.fy * g.u * g.v;
  g.c0 = g.k * cam.fy * cam.fy * (Scalar(1) + g.v * g.v);
  g.a = g.a0 + Scalar(kBlurPx2);
  g.b = g.b0;
  g.c = g.c0 + Scalar(kBlurPx2);
  g.det = g.a * g.c - g.b * g.b;
  return g;
}

/// dL/d(camera-frame point) and dL/d(log scale) from dL/d(mean2d, conic, depth). Linear in the
/// incoming gradient.
template <typename Scalar>
void geometry_backward(const Geometry<Scalar>& g, const CameraView<Scalar>& cam, Scalar g_mx, Scalar g_my,
                       Scalar g_A, Scalar g_B, Scalar g_C, Scalar g_depth, Eigen::Matrix<Scalar, 3, 1>& g_p,
                       Scalar& g_log_scale) {
  const Scalar a = g.a, b = g.b, c = g.c;
  const Scalar inv_det2 = Scalar(1) / (g.det * g.det);
  // Conic A = c/det, B = -b/det, C = a/det with det = a c - b^2.
  const Scalar g_a = (-c * c * g_A + b * c * g_B - b * b * g_C) * inv_det2;
  const Scalar g_b = (Scalar(2) * b * c * g_A - (g.det + Scalar(2) * b * b) * g_B + Scalar(2) * a * b * g_C) * inv_det2;
  const Scalar g_c = (-b * b * g_A + a * b * g_B - a * a * g_C) * inv_det2;
  // Covariance entries without blur are proportional to s^2 and to 1/z^2.
  const Scalar cov_dot = g_a * g.a0 + g_b * g.b0 + g_c * g.c0;
  g_log_scale = Scalar(2) * cov_dot;
  const Scalar x = g.p.x(), y = g.p.y(), iz = g.inv_z;
  Scalar gx = 0, gy = 0, gz = -Scalar(2) * iz * cov_dot;
  const Scalar k = g.k;
  if (g.u_free) {
    const Scalar g_u = g_a * Scalar(2) * k * cam.fx * cam.fx * g.u + g_b * k * cam.fx * cam.fy * g.v;
    gx += g_u * iz;
    gz -= g_u * g.u * iz;
  }
  if (g.v_free) {
    const Scalar g_v = g_b * k * cam.fx * cam.fy * g.u + g_c * Scalar(2) * k * cam.fy * cam.fy * g.v;
    gy += g_v * iz;
    gz -= g_v * g.v * iz;
  }
  // Projected mean (fx x/z + cx, fy y/z + cy), unclamped.
  gx += g_mx * cam.fx * iz;
  gy += g_my * cam.fy * iz;
  gz -= (g_mx * cam.fx * x + g_my * cam.fy * y) * iz * iz;
  gz += g_depth;
  g_p = {gx, gy, gz};
}

}  // namespace

template <typename Scalar>
void project_gaussian(const GaussianMapT<Scalar>& map, int i, const CameraView<Scalar>& cam,
                      ProjectedSplat<Scalar>& out) {
  out.visible = false;
  const Eigen::Matrix<Scalar, 3, 1> mean = map.means.row(i).transpose();
  const Scalar z = cam.camera_R_world.row(2).dot(mean) + cam.camera_t_world.z();
  if (!(z > cam.near_m)) return;
  const Scalar opacity = sigmoid(map.opacity_logits[i]);
  if (!(opacity >= Scalar(kMinAlpha))) return;
  const Geometry<Scalar> g = geometry_of(map, i, cam);
  const Scalar mx = cam.fx * g.p.x() * g.inv_z + cam.cx;
  const Scalar my = cam.fy * g.p.y() * g.inv_z + cam.cy;
  // Half-extents of the box: 3 sigma along the major axis, tightened per axis to where
  // opacity * exp(-0.5 d^T Q d) can still reach 1/255.
  const Scalar max_sigma = std::log(Scalar(255) * opacity);
  const Scalar mid = Scalar(0.5) * (g.a + g.c);
  const Scalar lambda_max = mid + std::sqrt(std::max(Scalar(0.1), mid * mid - g.det));
  const Scalar r3 = Scalar(3) * std::sqrt(lambda_max);
  const Scalar ex = std::min(r3, std::sqrt(Scalar(2) * max_sigma * g.a));
  const Scalar ey = std::min(r3, std::sqrt(Scalar(2) * max_sigma * g.c));
  // Pixel col has its centre at col + 0.5; keep the centres within [m - e, m + e].
  const Scalar W = Scalar(cam.width), H = Scalar(cam.height);
  // Clamped to [0, size] first, so truncation is floor and the casts cannot overflow.
  auto first = [](Scalar lo, Scalar size) {  // ceil(lo) clamped
    const Scalar c = std::clamp(lo, Scalar(0), size);
    const int i = static_cast<int>(c);
    return i + (Scalar(i) < c ? 1 : 0);
  };
  auto end = [](Scalar hi, Scalar size) {  // floor(hi) + 1 clamped
    return static_cast<int>(std::clamp(hi + Scalar(1), Scalar(0), size));
  };
  if (!(std::isfinite(mx) && std::isfinite(my))) return;
  out.x0 = first(mx - ex - Scalar(0.5), W);
  out.x1 = end(mx + ex - Scalar(0.5), W);
  out.y0 = first(my - ey - Scalar(0.5), H);
  out.y1 = end(my + ey - Scalar(0.5), H);
  if (!(out.x0 < out.x1 && out.y0 < out.y1)) return;
  out.tx0 = out.x0 / kTileSize;
  out.tx1 = (out.x1 - 1) / kTileSize + 1;
  out.ty0 = out.y0 / kTileSize;
  out.ty1 = (out.y1 - 1) / kTileSize + 1;
  const Scalar inv_det = Scalar(1) / g.det;
  out.mean_x = mx;
  out.mean_y = my;
  out.conic_a = g.c * inv_det;
  out.conic_b = -g.b * inv_det;
  out.conic_c = g.a * inv_det;
  out.opacity = opacity;
  out.max_sigma = max_sigma;
  for (int ch = 0; ch < 3; ++ch)
    out.rgb[ch] = std::max(Scalar(0), Scalar(0.5) + Scalar(kShC0) * map.colors(i, ch));
  out.depth_m = g.p.z();
  out.target = sigmoid(map.target_logits[i]);
  out.visible = true;
}

template <typename Scalar>
void project_gaussian_backward(const GaussianMapT<Scalar>& map, int i, const CameraView<Scalar>& cam,
                               const SplatGradient<Scalar>& g, GaussianGradientT<Scalar>& grad) {
  const Geometry<Scalar> geo = geometry_of(map, i, cam);
  Eigen::Matrix<Scalar, 3, 1> g_p;
  Scalar g_log_scale;
  geometry_backward(geo, cam, g.mean_x, g.mean_y, g.conic_a, g.conic_b, g.conic_c, g.depth_m, g_p, g_log_scale);
  grad.means.row(i) = (cam.camera_R_world.transpose() * g_p).transpose();
  grad.log_scales[i] = g_log_scale;
  const Scalar o = sigmoid(map.opacity_logits[i]);
  grad.opacity_logits[i] = g.opacity * o * (Scalar(1) - o);
  for (int ch = 0; ch < 3; ++ch)
    grad.colors(i, ch) = Scalar(0.5) + Scalar(kShC0) * map.colors(i, ch) > Scalar(0) ? g.rgb[ch] * Scalar(kShC0) : Scalar(0);
  const Scalar t = sigmoid(map.target_logits[i]);
  grad.target_logits[i] = g.target * t * (Scalar(1) - t);
}

template <typename Scalar>
Eigen::Matrix<Scalar, 3, 6> mean_gradient_map(const GaussianMapT<Scalar>& map, int i, const CameraView<Scalar>& cam) {
  const Geometry<Scalar> geo = geometry_of(map, i, cam);
  // Column j is geometry_backward with the j-th input gradient 1, the others 0. The 2D mean and the
  // depth columns are written out (what geometry_backward gives with those zeros, without its conic
  // arithmetic on zeros); the conic columns need it. Candidate-view Fisher calls this per visible
  // Gaussian per view.
  const Scalar iz = geo.inv_z;
  Eigen::Matrix<Scalar, 3, 6> camera_cols;
  camera_cols.col(0) << cam.fx * iz, Scalar(0), -(cam.fx * geo.p.x()) * iz * iz;
  camera_cols.col(1) << Scalar(0), cam.fy * iz, -(cam.fy * geo.p.y()) * iz * iz;
  for (int j = 2; j < 5; ++j) {
    Eigen::Matrix<Scalar, 3, 1> g_p;
    Scalar unused;
    geometry_backward(geo, cam, Scalar(0), Scalar(0), Scalar(j == 2), Scalar(j == 3), Scalar(j == 4), Scalar(0), g_p,
                      unused);
    camera_cols.col(j) = g_p;
  }
  camera_cols.col(5) << Scalar(0), Scalar(0), Scalar(1);
  return cam.camera_R_world.transpose() * camera_cols;
}

#define AGDDS_INSTANTIATE(S)                                                                                      \
  template CameraView<S> make_camera_view<S>(const camera::PinholeCamera&, const geometry::Pose&);                \
  template void project_gaussian<S>(const GaussianMapT<S>&, int, const CameraView<S>&, ProjectedSplat<S>&);       \
  template void project_gaussian_backward<S>(const GaussianMapT<S>&, int, const CameraView<S>&,                   \
                                             const SplatGradient<S>&, GaussianGradientT<S>&);                      \
  template Eigen::Matrix<S, 3, 6> mean_gradient_map<S>(const GaussianMapT<S>&, int, const CameraView<S>&);
AGDDS_INSTANTIATE(float)
AGDDS_INSTANTIATE(double)
#undef AGDDS_INSTANTIATE

}  // namespace agdds::splat::detail
