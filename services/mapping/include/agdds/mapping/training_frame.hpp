#pragma once
// The mapping library trains on frames::TrainingFrame (common/frames): the names below keep the
// library's code short; the definitions live in common/frames/include/agdds/frames/training_frame.hpp.

#include "agdds/frames/training_frame.hpp"

namespace agdds::mapping {

using frames::downsample_frame;
using frames::is_valid_depth;
using frames::TrainingFrame;

}  // namespace agdds::mapping
