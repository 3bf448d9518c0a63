#pragma once
// Pictures of a map next to what the camera saw: one row per view with the camera image, the
// map's render, both depths and both target masks.

#include <string>

#include "agdds/image_io/image_io.hpp"
#include "agdds/frames/training_frame.hpp"
#include "agdds/splat/render_images.hpp"

namespace agdds::frames {

/// camera | map render | camera depth | map depth | target mask | map target (p > 0.5), labelled.
/// Precondition: `rendered` is a render of `observed`'s camera (same size).
image_io::RgbImage camera_vs_map_row(const TrainingFrame& observed, const splat::RenderImages& rendered,
                                     const std::string& label);

}  // namespace agdds::frames
