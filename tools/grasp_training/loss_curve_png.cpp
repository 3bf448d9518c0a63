#include "loss_curve_png.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace agdds::grasp_training {

namespace {

struct Curve {
  std::string label;
  std::vector<double> values;
  cv::Scalar colour;
};

void draw_panel(cv::Mat& image, cv::Rect area, const std::string& title, const std::vector<Curve>& curves, int epochs) {
  const cv::Scalar black(0, 0, 0), grey(200, 200, 200);
  const int left = area.x + 70, right = area.x + area.width - 20, top = area.y + 30, bottom = area.y + area.height - 35;
  cv::rectangle(image, cv::Point(left, top), cv::Point(right, bottom), black, 1);
  cv::putText(image, title, cv::Point(left, area.y + 20), cv::FONT_HERSHEY_SIMPLEX, 0.5, black, 1, cv::LINE_AA);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Curve& c : curves)
    for (double v : c.values)
      if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
  if (hi - lo < 1e-12) hi = lo + 1.0;
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  for (int t = 0; t <= 4; ++t) {
    const double v = lo + (hi - lo) * t / 4.0;
    const int y = bottom - static_cast<int>(std::lround((bottom - top) * t / 4.0));
    cv::line(image, cv::Point(left, y), cv::Point(right, y), grey, 1);
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", v);
    cv::putText(image, text, cv::Point(area.x + 5, y + 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
  }
  const int span = std::max(1, epochs - 1);
  for (int e = 0; e < epochs; e += std::max(1, epochs / 8)) {
    const int x = left + (right - left) * e / span;
    cv::putText(image, std::to_string(e + 1), cv::Point(x - 5, bottom + 15), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
  }
  cv::putText(image, "epoch", cv::Point((left + right) / 2 - 20, bottom + 30), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
  int legend_x = left + 10;
  for (const Curve& c : curves) {
    std::vector<cv::Point> points;
    for (int e = 0; e < static_cast<int>(c.values.size()); ++e) {
      if (!std::isfinite(c.values[e])) continue;
      const int x = left + (right - left) * e / span;
      const int y = bottom - static_cast<int>(std::lround((bottom - top) * (c.values[e] - lo) / (hi - lo)));
      points.emplace_back(x, y);
    }
    if (points.size() == 1) cv::circle(image, points[0], 2, c.colour, -1, cv::LINE_AA);
    if (points.size() > 1) cv::polylines(image, points, false, c.colour, 2, cv::LINE_AA);
    cv::line(image, cv::Point(legend_x, top + 12), cv::Point(legend_x + 20, top + 12), c.colour, 2);
    cv::putText(image, c.label, cv::Point(legend_x + 25, top + 16), cv::FONT_HERSHEY_SIMPLEX, 0.4, black, 1, cv::LINE_AA);
    legend_x += 40 + 8 * static_cast<int>(c.label.size());
  }
}

}  // namespace

void write_loss_curves_png(const std::string& path, const std::vector<EpochRecord>& history, const std::string& title) {
  const int width = 900, panel = 260, header = 30;
  cv::Mat image(header + 3 * panel, width, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(image, title, cv::Point(10, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::vector<double> sm, ap, vap, vapf, vece;
  for (const EpochRecord& r : history) {
    sm.push_back(r.score_matching_loss);
    ap.push_back(r.average_precision_loss);
    vap.push_back(r.validation_ap_success);
    vapf.push_back(r.validation_ap_failure);
    vece.push_back(r.validation_ece_success);
  }
  const int epochs = static_cast<int>(history.size());
  const cv::Scalar blue(200, 80, 20), red(40, 40, 210), green(40, 150, 40);  // BGR
  draw_panel(image, cv::Rect(0, header, width, panel), "train: dual score-matching loss (L1, mean over epoch)",
             {{"score matching", sm, blue}}, epochs);
  draw_panel(image, cv::Rect(0, header + panel, width, panel), "train: dual AP loss 1/2(1-AP_S)+1/2(1-AP_F) (quantised)",
             {{"AP loss", ap, red}}, epochs);
  draw_panel(image, cv::Rect(0, header + 2 * panel, width, panel), "validation (held-out seeds)",
             {{"AP of p_S", vap, blue}, {"AP of p_F", vapf, green}, {"ECE of p_S", vece, red}}, epochs);
  if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write PNG");
}

}  // namespace agdds::grasp_training
