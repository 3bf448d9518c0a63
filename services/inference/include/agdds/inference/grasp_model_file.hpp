#pragma once
// The versioned weights file of the grasp model. Layout:
//   line 1: "agdds-grasp-model"                       (magic)
//   line 2: one JSON object: format_version, architecture (every GraspEnergyArchitecture field),
//           parameter_count, training_set_hash, command_line, and calibration {scale, bias} when
//           one was fitted (absent: identity)
//   then parameter_count little-endian IEEE doubles (GraspEnergyModel::parameters() order).
// Loading checks each part and throws std::runtime_error naming the file and the mismatch.

#include <optional>
#include <string>

#include "agdds/inference/grasp_energy_model.hpp"

namespace agdds::inference {

constexpr int kGraspModelFormatVersion = 1;

struct GraspModelFile {
  GraspEnergyModel model;
  std::string training_set_hash;  ///< identifies the data the weights were trained on
  std::string command_line;       ///< the command that produced the weights
};

/// Writes `model` to `path`. Throws std::runtime_error when the file cannot be written.
void save_grasp_model(const std::string& path, const GraspEnergyModel& model, const std::string& training_set_hash,
                      const std::string& command_line);

/// Reads a weights file. With `expected`, its architecture must equal the file's (the error names
/// the first differing setting). Throws std::runtime_error: missing file, wrong magic, other
/// format version, bad header, parameter count that does not match the architecture, truncated
/// or oversized payload, non-finite parameters.
GraspModelFile load_grasp_model(const std::string& path, const std::optional<GraspEnergyArchitecture>& expected = std::nullopt);

}  // namespace agdds::inference
