#include "agdds/image_io/image_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace agdds::image_io {
namespace {
cv::Mat to_mat(const RgbImage& im) {
  return cv::Mat(im.height, im.width, CV_8UC3, const_cast<std::uint8_t*>(im.rgb.data())).clone();
}
RgbImage from_mat(const cv::Mat& m) {
  RgbImage im;
  im.width = m.cols;
  im.height = m.rows;
  cv::Mat c = m.isContinuous() ? m : m.clone();
  im.rgb.assign(c.data, c.data + c.total() * 3);
  return im;
}
}  // namespace

void write_png(const std::string& path, const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != size_t(image.width) * image.height * 3)
    throw std::runtime_error("write_png " + path + ": image buffer does not match its size");
  cv::Mat bgr;
  cv::cvtColor(to_mat(image), bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(path, bgr)) throw std::runtime_error("cannot write " + path);
}

void write_png16(const std::string& path, int width, int height, const std::vector<std::uint16_t>& values) {
  if (width <= 0 || height <= 0 || values.size() != size_t(width) * height)
    throw std::runtime_error("write_png16 " + path + ": buffer does not match its size");
  const cv::Mat m(height, width, CV_16UC1, const_cast<std::uint16_t*>(values.data()));
  if (!cv::imwrite(path, m)) throw std::runtime_error("cannot write " + path);
}

std::vector<std::uint16_t> depth_to_mm(int width, int height, const float* depth_m) {
  const size_t n = size_t(width) * height;
  std::vector<std::uint16_t> mm(n, 0);
  for (size_t i = 0; i < n; ++i) {
    const double d = depth_m[i];
    if (!(d > 0)) continue;  // no return (NaN too) stays 0
    mm[i] = static_cast<std::uint16_t>(std::clamp(std::llround(std::min(d * 1000.0, 1e6)), 1ll, 65535ll));
  }
  return mm;
}

RgbImage from_unit_floats(int width, int height, const float* values, int channels) {
  if (channels != 1 && channels != 3) throw std::invalid_argument("from_unit_floats: channels must be 1 or 3");
  const size_t n = size_t(width) * height;
  RgbImage out{width, height, std::vector<std::uint8_t>(3 * n)};
  for (size_t p = 0; p < n; ++p)
    for (size_t k = 0; k < 3; ++k) {
      const float x = values[channels == 3 ? 3 * p + k : p];
      out.rgb[3 * p + k] = static_cast<std::uint8_t>(std::lround(255.0f * std::clamp(x, 0.0f, 1.0f)));
    }
  return out;
}

std::pair<float, float> depth_display_range(int width, int height, const float* depth_m) {
  const size_t n = size_t(width) * height;
  float min_m = 0.f, max_m = 0.f;
  std::vector<float> valid;
  for (size_t i = 0; i < n; ++i)
    if (depth_m[i] > 0) valid.push_back(depth_m[i]);
  if (!valid.empty()) {
    std::sort(valid.begin(), valid.end());
    min_m = valid[valid.size() * 2 / 100];
    max_m = valid[valid.size() * 98 / 100];
  }
  if (max_m <= min_m) max_m = min_m + 1e-3f;
  return {min_m, max_m};
}

RgbImage colorize_depth(int width, int height, const float* depth_m, float min_m, float max_m) {
  const size_t n = size_t(width) * height;
  if (min_m == 0.f && max_m == 0.f) std::tie(min_m, max_m) = depth_display_range(width, height, depth_m);
  cv::Mat gray(height, width, CV_8U);
  for (size_t i = 0; i < n; ++i) {
    const float t = std::clamp((depth_m[i] - min_m) / (max_m - min_m), 0.f, 1.f);
    gray.data[i] = static_cast<std::uint8_t>(255.f * (1.f - t));  // near = warm
  }
  cv::Mat coloured;
  cv::applyColorMap(gray, coloured, cv::COLORMAP_TURBO);
  cv::cvtColor(coloured, coloured, cv::COLOR_BGR2RGB);
  for (size_t i = 0; i < n; ++i)
    if (!(depth_m[i] > 0)) coloured.at<cv::Vec3b>(int(i / width), int(i % width)) = cv::Vec3b(0, 0, 0);
  return from_mat(coloured);
}

RgbImage with_depth_legend(const RgbImage& depth, float min_m, float max_m) {
  const int w = depth.width, bar_h = std::max(6, depth.height / 40), text_h = 16;
  // The bar is colorize_depth itself over a ramp from min_m to max_m, so it cannot disagree.
  std::vector<float> ramp(static_cast<size_t>(w));
  for (int x = 0; x < w; ++x) ramp[static_cast<size_t>(x)] = min_m + (max_m - min_m) * float(x) / float(std::max(1, w - 1));
  const RgbImage row = colorize_depth(w, 1, ramp.data(), min_m, max_m);
  cv::Mat strip(bar_h + text_h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int y = 0; y < bar_h; ++y)
    std::copy(row.rgb.begin(), row.rgb.end(), strip.ptr<std::uint8_t>(y));
  char near_text[48], far_text[48];
  std::snprintf(near_text, sizeof(near_text), "near %.3f m", min_m);
  std::snprintf(far_text, sizeof(far_text), "far %.3f m", max_m);
  const double scale = 0.4;
  int baseline = 0;
  const cv::Size far_size = cv::getTextSize(far_text, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline);
  cv::putText(strip, near_text, cv::Point(2, bar_h + text_h - 4), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::putText(strip, far_text, cv::Point(std::max(0, w - far_size.width - 2), bar_h + text_h - 4), cv::FONT_HERSHEY_SIMPLEX,
              scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::Mat out;
  cv::vconcat(to_mat(depth), strip, out);
  return from_mat(out);
}

RgbImage overlay_mask(int width, int height, const std::uint8_t* rgb, const std::uint8_t* mask) {
  cv::Mat img(height, width, CV_8UC3, const_cast<std::uint8_t*>(rgb));
  cv::Mat out = img.clone();
  cv::Mat m(height, width, CV_8U);
  for (int i = 0; i < width * height; ++i) m.data[i] = mask[i] ? 255 : 0;
  // Everything but the target is dimmed, so even a small target stands out.
  for (int i = 0; i < width * height; ++i)
    if (!m.data[i]) {
      auto& p = out.at<cv::Vec3b>(i / width, i % width);
      p = cv::Vec3b(static_cast<uint8_t>(0.3 * p[0]), static_cast<uint8_t>(0.3 * p[1]), static_cast<uint8_t>(0.3 * p[2]));
    }
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(m, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(out, contours, -1, cv::Scalar(255, 230, 0), 1);
  return from_mat(out);
}

RgbImage hstack(const std::vector<RgbImage>& images, const std::vector<std::string>& labels) {
  if (images.empty()) throw std::runtime_error("hstack of no images");
  const int h = images[0].height;
  std::vector<cv::Mat> parts;
  for (size_t k = 0; k < images.size(); ++k) {
    cv::Mat m = to_mat(images[k]);
    if (m.rows != h) cv::resize(m, m, cv::Size(std::max(1, m.cols * h / m.rows), h));
    if (k < labels.size() && !labels[k].empty()) {
      const double scale = std::max(0.35, h / 480.0);
      cv::putText(m, labels[k], cv::Point(6, int(18 * scale / 0.5)), cv::FONT_HERSHEY_SIMPLEX, scale,
                  cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
      cv::putText(m, labels[k], cv::Point(6, int(18 * scale / 0.5)), cv::FONT_HERSHEY_SIMPLEX, scale,
                  cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
    parts.push_back(m);
  }
  cv::Mat out;
  cv::hconcat(parts, out);
  return from_mat(out);
}

RgbImage vstack(const std::vector<RgbImage>& images) {
  if (images.empty()) throw std::runtime_error("vstack of no images");
  const int w = images[0].width;
  std::vector<cv::Mat> parts;
  for (const auto& im : images) {
    cv::Mat m = to_mat(im);
    if (m.cols != w) cv::resize(m, m, cv::Size(w, std::max(1, m.rows * w / m.cols)));
    parts.push_back(m);
  }
  cv::Mat out;
  cv::vconcat(parts, out);
  return from_mat(out);
}

}  // namespace agdds::image_io
