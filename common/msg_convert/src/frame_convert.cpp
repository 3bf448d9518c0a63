#include "agdds/msg_convert/frame_convert.hpp"

#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/validate.hpp"

namespace agdds::msg_convert {

msg::RgbdFrame to_frame_msg(const frames::RgbdFrame& frame, const camera::PinholeCamera& camera,
                            const geometry::Pose& world_T_camera) {
  msg::RgbdFrame m;
  m.header().frame_id("world");
  m.intrinsics(to_msg(camera));
  m.camera_pose(to_msg(world_T_camera));
  m.rgb(frame.rgb);
  m.depth_m(frame.depth_m);
  m.target_mask().resize(frame.target_mask.size());
  for (size_t i = 0; i < frame.target_mask.size(); ++i) m.target_mask()[i] = frame.target_mask[i] ? 1 : 0;
  m.instance_ids(frame.instance);
  return m;
}

Expected<frames::TrainingFrame> to_training_frame(const msg::RgbdFrame& m, const FrameConversionSettings& settings) {
  if (std::string why = validate_rgbd_frame(m); !why.empty()) return Failure::invalid_argument(why);
  if (settings.downsample < 1) return Failure::invalid_argument("downsample factor must be >= 1");
  const camera::PinholeCamera cam = to_camera(m.intrinsics());
  if (cam.width < settings.downsample || cam.height < settings.downsample)
    return Failure::invalid_argument("the image (" + std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                                     ") is smaller than the downsampling factor " + std::to_string(settings.downsample));
  frames::TrainingFrame f = frames::TrainingFrame::blank(cam, to_pose(m.camera_pose()));
  const std::size_t n = f.depth_m.size();
  const bool have_ids = m.instance_ids().size() == n;
  bool any_ignored = false;
  if (settings.ignore_robot && have_ids) f.ignore_mask.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (settings.ignore_robot && have_ids && m.instance_ids()[i] == frames::kRobotInstanceId) {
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
  return frames::downsample_frame(f, settings.downsample);
}

}  // namespace agdds::msg_convert
