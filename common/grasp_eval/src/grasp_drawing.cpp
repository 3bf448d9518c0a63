#include "agdds/grasp_eval/grasp_drawing.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "agdds/grasp/gripper.hpp"

namespace agdds::grasp_eval {

namespace {

using Segment = std::pair<Eigen::Vector3d, Eigen::Vector3d>;
using Gripper = grasp::PandaLikeGripper;

void add_box(const geometry::Pose& world_T_tcp, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
             std::vector<Segment>& out) {
  auto corner = [&](int i) {
    return world_T_tcp * Eigen::Vector3d(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z());
  };
  for (int i = 0; i < 8; ++i)
    for (int bit = 1; bit < 8; bit <<= 1)
      if (!(i & bit)) out.emplace_back(corner(i), corner(i | bit));
}

cv::Mat to_mat(const image_io::RgbImage& image) {
  cv::Mat m(image.height, image.width, CV_8UC3);
  std::copy(image.rgb.begin(), image.rgb.end(), m.data);
  return m;
}

image_io::RgbImage from_mat(const cv::Mat& m) {
  image_io::RgbImage image;
  image.width = m.cols;
  image.height = m.rows;
  image.rgb.assign(m.data, m.data + m.total() * 3);
  return image;
}

cv::Scalar rgb_scalar(const Eigen::Vector3i& c) { return cv::Scalar(c.x(), c.y(), c.z()); }

}  // namespace

std::vector<Segment> gripper_wireframe_world(const geometry::Pose& world_T_tcp, double opening_m) {
  std::vector<Segment> out;
  const double half = 0.5 * std::clamp(opening_m, 0.0, 2 * Gripper::kFingerStrokeM);
  const Eigen::Vector3d palm_half(0.5 * Gripper::kPalmSizeXM, 0.5 * Gripper::kPalmSizeYM, 0.5 * Gripper::kPalmSizeZM);
  const Eigen::Vector3d palm_centre(0, 0, Gripper::kPalmCentreZM);
  add_box(world_T_tcp, palm_centre - palm_half, palm_centre + palm_half, out);
  const double y = 0.5 * Gripper::kFingerWidthM, z0 = Gripper::kFingerBaseZM, z1 = z0 + Gripper::kFingerLengthM;
  add_box(world_T_tcp, {half, -y, z0}, {half + Gripper::kFingerThicknessM, y, z1}, out);
  add_box(world_T_tcp, {-half - Gripper::kFingerThicknessM, -y, z0}, {-half, y, z1}, out);
  out.emplace_back(world_T_tcp * Eigen::Vector3d(0, 0, Gripper::kPalmCentreZM + palm_half.z()), world_T_tcp.translation());
  return out;
}

Eigen::Vector3i p_success_colour(double p) {
  p = std::clamp(p, 0.0, 1.0);
  if (p < 0.5) return {230, static_cast<int>(std::lround(460 * p)), 30};
  return {static_cast<int>(std::lround(230 * (2 - 2 * p))), 230, 30};
}

image_io::RgbImage draw_grasps(const image_io::RgbImage& background, const camera::PinholeCamera& camera,
                               const geometry::Pose& world_T_camera, std::vector<GraspDrawing> grasps,
                               const std::string& caption) {
  if (background.width != camera.width || background.height != camera.height ||
      background.rgb.size() != static_cast<std::size_t>(3 * camera.width * camera.height))
    throw std::invalid_argument("draw_grasps: the background does not match the camera size");
  cv::Mat image = to_mat(background);
  std::stable_sort(grasps.begin(), grasps.end(),
                   [](const GraspDrawing& a, const GraspDrawing& b) { return a.p_success < b.p_success; });
  const geometry::Pose camera_T_world = world_T_camera.inverse();
  constexpr double kNearM = 0.01;
  const int thickness = std::max(1, camera.width / 320);
  for (const GraspDrawing& g : grasps) {
    const cv::Scalar colour = rgb_scalar(p_success_colour(g.p_success));
    for (const Segment& s : gripper_wireframe_world(g.world_T_tcp, g.opening_m)) {
      Eigen::Vector3d a = camera_T_world * s.first, b = camera_T_world * s.second;
      if (a.z() < kNearM && b.z() < kNearM) continue;
      if (a.z() < kNearM) a = b + (a - b) * ((b.z() - kNearM) / (b.z() - a.z()));  // clip at the near plane
      if (b.z() < kNearM) b = a + (b - a) * ((a.z() - kNearM) / (a.z() - b.z()));
      const Eigen::Vector2d pa = camera.project(a), pb = camera.project(b);
      // Sub-pixel coordinates with 4 fractional bits; lines far outside the image are clipped by OpenCV.
      auto fixed = [](const Eigen::Vector2d& p) {
        return cv::Point(static_cast<int>(std::lround(std::clamp(p.x(), -1e5, 1e5) * 16)),
                         static_cast<int>(std::lround(std::clamp(p.y(), -1e5, 1e5) * 16)));
      };
      cv::line(image, fixed(pa), fixed(pb), colour, thickness, cv::LINE_AA, 4);
    }
  }
  // Colour bar on the right.
  const int bar_w = std::max(70, camera.width / 6), h = camera.height;
  cv::Mat bar(h, bar_w, CV_8UC3, cv::Scalar(255, 255, 255));
  const int top = 44, bottom = h - 20, x0 = 10, x1 = 28;
  for (int y = top; y <= bottom; ++y) {
    const double p = static_cast<double>(bottom - y) / std::max(1, bottom - top);
    cv::line(bar, {x0, y}, {x1, y}, rgb_scalar(p_success_colour(p)));
  }
  cv::rectangle(bar, {x0, top}, {x1, bottom}, cv::Scalar(0, 0, 0));
  for (int k = 0; k <= 4; ++k) {
    const int y = bottom - k * (bottom - top) / 4;
    char text[16];
    std::snprintf(text, sizeof(text), "%.2f", k / 4.0);
    cv::putText(bar, text, {x1 + 4, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.35, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(bar, "p_S", {x0, 36}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::Mat out;
  cv::hconcat(image, bar, out);
  if (!caption.empty()) {
    cv::rectangle(out, {0, 0}, {out.cols, 16}, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::putText(out, caption, {4, 12}, cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  return from_mat(out);
}

image_io::RgbImage draw_reliability_diagram(const Calibration& c, const std::string& title, int size_px) {
  cv::Mat m(size_px, size_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const int left = 42, right = size_px - 12, top = 40, bottom = size_px - 36;
  auto px = [&](double x) { return left + static_cast<int>(std::lround(x * (right - left))); };
  auto py = [&](double y) { return bottom - static_cast<int>(std::lround(y * (bottom - top))); };
  const int bins = static_cast<int>(c.bins.size());
  for (int b = 0; b < bins; ++b) {
    const CalibrationBin& bin = c.bins[b];
    if (bin.count == 0) continue;
    const double lo = static_cast<double>(b) / bins, hi = static_cast<double>(b + 1) / bins;
    cv::rectangle(m, {px(lo) + 1, py(bin.accuracy)}, {px(hi) - 1, py(0)}, cv::Scalar(70, 120, 200), cv::FILLED);
    // The gap to the bin's mean confidence.
    cv::rectangle(m, {px(lo) + 1, std::min(py(bin.accuracy), py(bin.mean_confidence))},
                  {px(hi) - 1, std::max(py(bin.accuracy), py(bin.mean_confidence))}, cv::Scalar(230, 80, 60), 1);
    // The bin's count above its bar (alternating heights so neighbours do not overlap).
    cv::putText(m, std::to_string(bin.count),
                {px(lo) + 1, std::min(py(bin.accuracy), py(bin.mean_confidence)) - 4 - (b % 2) * 10},
                cv::FONT_HERSHEY_SIMPLEX, 0.28, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
  }
  cv::line(m, {px(0), py(0)}, {px(1), py(1)}, cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
  cv::rectangle(m, {px(0), py(1)}, {px(1), py(0)}, cv::Scalar(0, 0, 0));
  for (int k = 0; k <= 4; ++k) {
    char text[8];
    std::snprintf(text, sizeof(text), "%.2f", k / 4.0);
    cv::putText(m, text, {px(k / 4.0) - 12, bottom + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.33, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::putText(m, text, {4, py(k / 4.0) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.33, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  }
  cv::putText(m, "predicted p_S", {px(0.35), bottom + 30}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  char line[96];
  std::snprintf(line, sizeof(line), "n %d, ECE %.3f; bars: success rate, red: mean p_S", c.count, c.expected_calibration_error);
  cv::putText(m, title, {6, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.36, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(m, line, {6, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.36, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return from_mat(m);
}

}  // namespace agdds::grasp_eval
