#include "frame_conversion.hpp"

#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/validate.hpp"

namespace agdds::mapping {

std::variant<TrainingFrame, std::string> to_training_frame(const msg::RgbdFrame& m,
                                                           const FrameConversionSettings& settings) {
  if (std::string why = msg_convert::validate_rgbd_frame(m); !why.empty()) return why;
  if (settings.downsample < 1) return "downsample factor must be >= 1";
  const camera::PinholeCamera cam = msg_convert::to_camera(m.intrinsics());
  if (cam.width < settings.downsample || cam.height < settings.downsample)
    return "the image (" + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
           ") is smaller than the downsampling factor " + std::to_string(settings.downsample);
  TrainingFrame f = TrainingFrame::blank(cam, msg_convert::to_pose(m.camera_pose()));
  const std::size_t n = f.depth_m.size();
  const bool have_ids = m.instance_ids().size() == n;
  bool any_ignored = false;
  if (settings.ignore_robot && have_ids) f.ignore_mask.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (settings.ignore_robot && have_ids && m.instance_ids()[i] == kRobotInstanceId) {
      f.ignore_mask[i] = 1;
      any_ignored = true;
      continue;  // blank: no return
    }
    const float d = m.depth_m()[i];
    if (d <= 0.0f) continue;  // background: black, no return
    f.depth_m[i] = d;
    for (std::size_t k = 0; k < 3; ++k) f.rgb[3 * i + k] = static_cast<float>(m.rgb()[3 * i + k]) / 255.0f;
    f.target_mask[i] = m.target_mask()[i] ? 1.0f : 0.0f;
  }
  if (!any_ignored) f.ignore_mask.clear();
  return downsample_frame(f, settings.downsample);
}

}  // namespace agdds::mapping
