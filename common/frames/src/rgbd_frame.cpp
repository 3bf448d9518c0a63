#include "agdds/frames/rgbd_frame.hpp"

#include <algorithm>

namespace agdds::frames {

double RgbdFrame::valid_depth_ratio() const {
  if (depth_m.empty()) return 0.0;
  const auto valid = std::count_if(depth_m.begin(), depth_m.end(), [](float d) { return d > 0.0f; });
  return static_cast<double>(valid) / static_cast<double>(depth_m.size());
}

}  // namespace agdds::frames
