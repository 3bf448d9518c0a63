#include "agdds/arm_sim/rgbd_renderer.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace agdds::arm_sim {
namespace {

using Vec3f = Eigen::Vector3f;

struct Raster {
  int W, H;
  float fx, fy, cx, cy, far_m;
  std::vector<float>& zbuf;
  RgbdFrame& out;

  // One triangle with all vertices at z >= near, in camera coordinates.
  void triangle(const Vec3f& a, const Vec3f& b, const Vec3f& c, const std::uint8_t* rgb, std::uint16_t instance) {
    const float ia = 1.0f / a.z(), ib = 1.0f / b.z(), ic = 1.0f / c.z();
    const float ax = fx * a.x() * ia + cx, ay = fy * a.y() * ia + cy;
    const float bx = fx * b.x() * ib + cx, by = fy * b.y() * ib + cy;
    const float qx = fx * c.x() * ic + cx, qy = fy * c.y() * ic + cy;
    const float area = (bx - ax) * (qy - ay) - (by - ay) * (qx - ax);
    if (std::abs(area) < 1e-12f) return;
    // Pixel (col, row) is sampled at its centre (col + 0.5, row + 0.5), as in PinholeCamera.
    const int c0 = std::max(0, static_cast<int>(std::ceil(std::min({ax, bx, qx}) - 0.5f)));
    const int c1 = std::min(W - 1, static_cast<int>(std::floor(std::max({ax, bx, qx}) - 0.5f)));
    const int r0 = std::max(0, static_cast<int>(std::ceil(std::min({ay, by, qy}) - 0.5f)));
    const int r1 = std::min(H - 1, static_cast<int>(std::floor(std::max({ay, by, qy}) - 0.5f)));
    if (c0 > c1 || r0 > r1) return;
    const float inv_area = 1.0f / area;
    // Barycentric weights are affine in (x, y): w = A x + B y + C, stepped along rows.
    const float A0 = -(qy - by) * inv_area, B0 = (qx - bx) * inv_area;
    const float A1 = -(ay - qy) * inv_area, B1 = (ax - qx) * inv_area;
    const float A2 = -(by - ay) * inv_area, B2 = (bx - ax) * inv_area;
    const float C0 = ((qx - bx) * (-by) - (qy - by) * (-bx)) * inv_area;
    const float C1 = ((ax - qx) * (-qy) - (ay - qy) * (-qx)) * inv_area;
    const float C2 = ((bx - ax) * (-ay) - (by - ay) * (-ax)) * inv_area;
    constexpr float kEps = -1e-6f;
    for (int r = r0; r <= r1; ++r) {
      const float y = r + 0.5f, x = c0 + 0.5f;
      float w0 = A0 * x + B0 * y + C0, w1 = A1 * x + B1 * y + C1, w2 = A2 * x + B2 * y + C2;
      const int row = r * W;
      for (int col = c0; col <= c1; ++col, w0 += A0, w1 += A1, w2 += A2) {
        if (w0 < kEps || w1 < kEps || w2 < kEps) continue;
        // 1/z is affine in screen space, so perspective-correct depth interpolates 1/z.
        const float z = 1.0f / (w0 * ia + w1 * ib + w2 * ic);
        const int i = row + col;
        if (z >= zbuf[i] || z > far_m) continue;
        zbuf[i] = z;
        out.instance[i] = instance;
        out.rgb[3 * i] = rgb[0];
        out.rgb[3 * i + 1] = rgb[1];
        out.rgb[3 * i + 2] = rgb[2];
      }
    }
  }
};

// Keeps the part of triangle (a, b, c) with z >= near (Sutherland-Hodgman against one plane);
// returns the number of polygon vertices written to `poly` (0, 3 or 4).
int clip_near(const Vec3f& a, const Vec3f& b, const Vec3f& c, float near_m, Vec3f poly[4]) {
  const Vec3f in[3] = {a, b, c};
  int n = 0;
  for (int k = 0; k < 3; ++k) {
    const Vec3f& p = in[k];
    const Vec3f& q = in[(k + 1) % 3];
    const bool p_in = p.z() >= near_m, q_in = q.z() >= near_m;
    if (p_in) poly[n++] = p;
    if (p_in != q_in) {
      const float t = (near_m - p.z()) / (q.z() - p.z());
      poly[n++] = p + t * (q - p);
    }
  }
  return n;
}

}  // namespace

RgbdFrame render_rgbd(const std::vector<RenderItem>& items, const camera::PinholeCamera& cam, const Pose& world_T_camera,
                      std::uint16_t target_instance, const DepthNoise& noise) {
  const std::string why = cam.validate();
  if (!why.empty()) throw std::invalid_argument("render_rgbd: " + why);
  if (!world_T_camera.matrix().allFinite()) throw std::invalid_argument("render_rgbd: camera pose is not finite");
  const int W = cam.width, H = cam.height, N = W * H;
  RgbdFrame out;
  out.width = W;
  out.height = H;
  out.rgb.resize(3 * static_cast<size_t>(N));
  for (int i = 0; i < N; ++i) {
    // Background: a dim grey-blue "room" where nothing returns depth.
    out.rgb[3 * i] = 48;
    out.rgb[3 * i + 1] = 52;
    out.rgb[3 * i + 2] = 60;
  }
  out.instance.assign(N, kInstanceNone);
  std::vector<float> zbuf(N, std::numeric_limits<float>::infinity());
  Raster raster{W, H, float(cam.fx), float(cam.fy), float(cam.cx), float(cam.cy), float(cam.far_m), zbuf, out};
  const float near_m = static_cast<float>(cam.near_m);

  const Pose camera_T_world = world_T_camera.inverse(Eigen::Isometry);
  // Light from above, slightly from the robot's side, plus ambient: objects read as solids.
  const Vec3f light_cam = (camera_T_world.linear() * Eigen::Vector3d(-0.3, 0.2, 1.0).normalized()).cast<float>();
  std::vector<Vec3f> v;
  for (const RenderItem& item : items) {
    if (!item.mesh) throw std::invalid_argument("render_rgbd: item without mesh");
    const Eigen::Matrix4f M = (camera_T_world * item.world_T_mesh).matrix().cast<float>();
    const Eigen::Matrix3f R = M.topLeftCorner<3, 3>();
    const Vec3f t = M.topRightCorner<3, 1>();
    v.resize(item.mesh->vertices.size());
    for (size_t k = 0; k < v.size(); ++k) v[k] = R * item.mesh->vertices[k].cast<float>() + t;
    for (const Eigen::Vector3i& tri : item.mesh->triangles) {
      const Vec3f &a = v[tri[0]], &b = v[tri[1]], &c = v[tri[2]];
      if (a.z() < near_m && b.z() < near_m && c.z() < near_m) continue;
      const Vec3f n = (b - a).cross(c - a);
      if (n.dot(a) >= 0.0f) continue;  // back face: the camera is behind its plane
      const float lambert = std::max(0.0f, n.dot(light_cam) / (n.norm() + 1e-30f));
      const float shade = 0.35f + 0.65f * lambert;
      std::uint8_t rgb[3];
      for (int ch = 0; ch < 3; ++ch) rgb[ch] = static_cast<std::uint8_t>(std::clamp(item.rgb[ch] * shade * 255.0f, 0.0f, 255.0f));
      if (a.z() >= near_m && b.z() >= near_m && c.z() >= near_m) {
        raster.triangle(a, b, c, rgb, item.instance);
      } else {
        Vec3f poly[4];
        const int n_poly = clip_near(a, b, c, near_m, poly);
        for (int k = 1; k + 1 < n_poly; ++k) raster.triangle(poly[0], poly[k], poly[k + 1], rgb, item.instance);
      }
    }
  }

  out.depth_m.assign(N, 0.0f);
  out.target_mask.assign(N, 0);
  std::mt19937 rng(noise.seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  for (int i = 0; i < N; ++i) {
    if (!std::isfinite(zbuf[i])) continue;
    float z = zbuf[i];
    if (noise.std_at_1m_m > 0.0) z = std::max(near_m, z + static_cast<float>(noise.std_at_1m_m) * z * z * gauss(rng));
    out.depth_m[i] = z;
    if (out.instance[i] == target_instance && target_instance != kInstanceNone) out.target_mask[i] = 255;
  }
  return out;
}

}  // namespace agdds::arm_sim
