#pragma once
// A small synthetic ground truth for the mapping tests: a map of 36 Gaussians on a gently curved
// surface, rendered by the splat renderer into 48 x 48 downward-looking views, and helpers to
// compare maps.

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>

#include "agdds/mapping/map_trainer.hpp"
#include "agdds/mapping/training_frame.hpp"
#include "agdds/splat/splat_renderer.hpp"

namespace agdds::mapping {
namespace {

constexpr int kSize = 48;

// 6 x 6 Gaussians on a gently curved surface around z = 0, sigma 6 cm, opacity 0.95, colours and
// target membership varying over the grid.
splat::GaussianMap ground_truth() {
  splat::GaussianMap m;
  m.resize(36);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      const int i = r * 6 + c;
      const double x = -0.3 + 0.12 * c, y = -0.3 + 0.12 * r;
      m.means(i, 0) = static_cast<float>(x);
      m.means(i, 1) = static_cast<float>(y);
      m.means(i, 2) = static_cast<float>(0.05 * std::sin(4.0 * x) * std::cos(3.0 * y));
      m.log_scales[i] = static_cast<float>(std::log(0.06));
      m.opacity_logits[i] = static_cast<float>(std::log(0.95 / 0.05));
      const double rgb[3] = {0.15 + 0.7 * c / 5.0, 0.85 - 0.7 * r / 5.0, (r + c) % 2 ? 0.2 : 0.8};
      for (int k = 0; k < 3; ++k) m.colors(i, k) = static_cast<float>((rgb[k] - 0.5) / splat::kShC0);
      m.target_logits[i] = c < 3 ? 4.0f : -4.0f;
    }
  }
  return m;
}

// A 48 x 48 camera (fx = 48, 90 degree field of view) `height` above the surface looking straight
// down, shifted by (dx, dy).
TrainingFrame view_of(const splat::GaussianMap& map, double dx, double dy, double height = 1.0) {
  camera::PinholeCamera cam;
  cam.width = cam.height = kSize;
  cam.fx = cam.fy = kSize;
  cam.cx = cam.cy = kSize / 2.0;
  geometry::Pose pose = geometry::Pose::Identity();
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitX();
  R.col(1) = -Eigen::Vector3d::UnitY();
  R.col(2) = -Eigen::Vector3d::UnitZ();
  pose.linear() = R;
  pose.translation() = Eigen::Vector3d(dx, dy, height);
  splat::SplatRenderer renderer(splat::RenderSettings{1});
  splat::RenderImages img;
  renderer.render(map, cam, pose, img);
  TrainingFrame f = TrainingFrame::blank(cam, pose);
  for (int p = 0; p < img.pixel_count(); ++p) {
    const std::size_t i = static_cast<std::size_t>(p);
    for (int k = 0; k < 3; ++k) f.rgb[3 * i + k] = std::clamp(img.rgb[3 * i + k], 0.0f, 1.0f);
    f.depth_m[i] = img.alpha[i] > 0.5f ? img.depth_m[i] : 0.0f;
    f.target_mask[i] = std::clamp(img.target[i], 0.0f, 1.0f);
  }
  EXPECT_TRUE(f.validate().empty()) << f.validate();
  return f;
}

double held_out_psnr(const splat::GaussianMap& map, const TrainingFrame& f) {
  splat::SplatRenderer renderer(splat::RenderSettings{1});
  splat::RenderImages img;
  renderer.render(map, f.camera, f.world_T_camera, img);
  return rgb_psnr(img.rgb, f.rgb);
}

bool bitwise_equal(const splat::GaussianMap& a, const splat::GaussianMap& b) {
  return a.size() == b.size() && a.means == b.means && a.log_scales == b.log_scales &&
         a.opacity_logits == b.opacity_logits && a.colors == b.colors && a.target_logits == b.target_logits;
}

}  // namespace
}  // namespace agdds::mapping
