#pragma once
// Export of a recording's images and maps to files that standard viewers and tools open: every
// agdds::msg::RgbdFrame to four PNGs (colour, depth colour map, metric depth in millimetres as a
// 16-bit grey PNG, target mask) plus one entry in a nerfstudio transforms.json, and every
// agdds::msg::GaussianMap to a 3DGS .ply (splat::write_3dgs_ply). The messages are deserialized
// from the recorded CDR with the generated types; the recorder itself stays type-agnostic.
//
// Camera convention of transforms.json. Our RgbdFrame.camera_pose is world_T_camera with the
// camera in the OpenCV optical frame (x right, y down, z forward: common/camera,
// idl/common.idl). nerfstudio and instant-ngp want camera-to-world with an OpenGL camera (x
// right, y up, z back: it looks down -z). So transform_matrix = world_T_camera * diag(1, -1, -1, 1)
// (the camera's y and z axes negated, the position unchanged), and back:
// world_T_camera = transform_matrix * diag(1, -1, -1, 1). Intrinsics are copied unchanged: our
// pixel (u, v) has its centre at (u + 0.5, v + 0.5), as in nerfstudio.

#include <cstdint>
#include <string>
#include <vector>

namespace agdds::mcap_info {

inline constexpr const char* kRgbdFrameType = "agdds::msg::RgbdFrame";
inline constexpr const char* kGaussianMapType = "agdds::msg::GaussianMap";
inline constexpr const char* kTransformsFile = "transforms.json";  ///< in output_dir

struct ExportOptions {
  std::string output_dir;                    ///< created if missing
  std::vector<std::string> include, exclude;  ///< topic globs (as the recorder's); empty include: all
};

struct ExportResult {
  uint64_t frames = 0, maps = 0;       ///< messages exported
  std::vector<std::string> files;       ///< written, in recording order (transforms.json last)
  std::vector<std::string> skipped;     ///< one reason per message that could not be exported
  std::string transforms_file;          ///< the transforms.json written; empty when no frame was exported
  std::vector<std::string> episodes;    ///< distinct episode_ids of the exported frames, in order
};

/// Exports from the files of one recording (in order) into
///   <output_dir>/<topic, '/' as '_'>/frame_<k>_view<view_id>_{rgb,depth,depth_mm,mask}.png
///   <output_dir>/<topic, '/' as '_'>/map_<k>_v<map_version>.ply
///   <output_dir>/transforms.json (nerfstudio layout; every exported frame, in recording order)
/// where k counts the topic's messages from 0 over the whole recording. _depth_mm.png is the
/// depth in whole millimetres (image_io::depth_to_mm: 0 = no depth, clamped at 65535).
/// transforms.json has the first frame's intrinsics at the top (camera_model OPENCV, fl_x, fl_y,
/// cx, cy, w, h, zero k1 k2 p1 p2); a frame with other intrinsics carries its own. Each entry of
/// "frames" has file_path and depth_file_path (relative to output_dir), transform_matrix (see
/// the convention above) and our fields view_id, episode_id, topic, message_index, log_time_ns.
/// A message that does not deserialize or validate is skipped with its reason. Throws
/// mcap::McapError on an unreadable file and std::runtime_error when an output cannot be written.
ExportResult export_recording(const std::vector<std::string>& files, const ExportOptions& options);

}  // namespace agdds::mcap_info
