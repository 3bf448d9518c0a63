#pragma once
// Conversion of a recording into an MCAP file that Foxglove opens with its well-known schemas
// (JSON message encoding, "jsonschema" schemas from foxglove_schemas.hpp), so an episode shows in
// Foxglove's Image and 3D panels without any plugin:
//   RgbdFrame topic T  -> T/rgb (RawImage rgb8), T/depth (RawImage 32FC1, metres, 0 = no return),
//                         T/mask (RawImage mono8, 255 on the target), T/calibration
//                         (CameraCalibration, plumb_bob with zero distortion), and /tf
//                         (FrameTransform world -> camera, the frame's world_T_camera)
//   GaussianMap topic T -> T/means (PointCloud in "world": x y z float32, red green blue alpha
//                         uint8 from the SH DC colour, target_probability and opacity float32)
//   GraspSet topic T    -> T/grasps (SceneUpdate in "world": one arrow per grasp along its approach
//                         axis ending at the grasp point, red (p_S 0) to green (p_S 1), its
//                         numbers as metadata; each set replaces the previous one)
//   GraspOutcome topic T -> T/executed (SceneUpdate: the executed grasp, coloured by outcome)
// Every converted message keeps the recording's log time (and uses it as its timestamp, so the
// image, its calibration and its camera transform share one time).
//
// Camera frame: images are in "camera", the OpenCV optical frame of our RgbdFrame.camera_pose
// (x right, y down, z forward), which is also Foxglove's image frame convention.

#include <cstdint>
#include <string>
#include <vector>

#include "agdds/mcap/records.hpp"

namespace agdds::mcap_info {

inline constexpr const char* kGraspSetType = "agdds::msg::GraspSet";
inline constexpr const char* kGraspOutcomeType = "agdds::msg::GraspOutcome";
inline constexpr const char* kFoxgloveWorldFrame = "world";
inline constexpr const char* kFoxgloveCameraFrame = "camera";
inline constexpr const char* kFoxgloveTfTopic = "/tf";

struct FoxgloveOptions {
  std::string output_file;
  std::vector<std::string> include, exclude;  ///< topic globs of the recording; empty include: all
  mcap::Compression compression = mcap::Compression::kZstd;
};

struct FoxgloveResult {
  uint64_t frames = 0, maps = 0, grasp_sets = 0, outcomes = 0;  ///< recorded messages converted
  uint64_t messages = 0;                                         ///< Foxglove messages written
  std::vector<std::string> topics;                               ///< output topics, in order of creation
  std::vector<std::string> skipped;                              ///< one reason per message not converted
};

/// Converts the files of one recording (in order) into options.output_file, written through a
/// temporary name so a failed conversion leaves no half file. A message that does not
/// deserialize or validate is skipped with its reason. Throws mcap::McapError on an unreadable
/// input and std::runtime_error when the output cannot be written.
FoxgloveResult export_foxglove(const std::vector<std::string>& files, const FoxgloveOptions& options);

}  // namespace agdds::mcap_info
