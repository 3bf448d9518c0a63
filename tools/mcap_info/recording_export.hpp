#pragma once
// Export of a recording's images and maps to files that standard viewers open: every
// agdds::msg::RgbdFrame to three PNGs (colour, depth colour map, target mask) and every
// agdds::msg::GaussianMap to a 3DGS .ply (splat::write_3dgs_ply). The messages are deserialized
// from the recorded CDR with the generated types; the recorder itself stays type-agnostic.

#include <cstdint>
#include <string>
#include <vector>

namespace agdds::mcap_info {

inline constexpr const char* kRgbdFrameType = "agdds::msg::RgbdFrame";
inline constexpr const char* kGaussianMapType = "agdds::msg::GaussianMap";

struct ExportOptions {
  std::string output_dir;                    ///< created if missing
  std::vector<std::string> include, exclude;  ///< topic globs (as the recorder's); empty include: all
};

struct ExportResult {
  uint64_t frames = 0, maps = 0;       ///< messages exported
  std::vector<std::string> files;       ///< written, in recording order
  std::vector<std::string> skipped;     ///< one reason per message that could not be exported
};

/// Exports from the files of one recording (in order) into
///   <output_dir>/<topic, '/' as '_'>/frame_<k>_view<view_id>_{rgb,depth,mask}.png
///   <output_dir>/<topic, '/' as '_'>/map_<k>_v<map_version>.ply
/// where k counts the topic's messages from 0 over the whole recording. A message that does not
/// deserialize or validate is skipped with its reason. Throws mcap::McapError on an unreadable
/// file and std::runtime_error when an output cannot be written.
ExportResult export_recording(const std::vector<std::string>& files, const ExportOptions& options);

}  // namespace agdds::mcap_info
