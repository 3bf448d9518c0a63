#pragma once
#include "agdds/grasp/grasp_coordinates.hpp"

namespace agdds::inference {
/// Throws std::invalid_argument("<who>: ...") unless g is finite with an orthonormal rotation.
void check_grasp_pose(const grasp::Pose& g, const char* who);
}  // namespace agdds::inference
