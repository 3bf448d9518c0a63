#pragma once
// GaussianMap / FisherDiagonal messages <-> the splat library's struct-of-arrays map. The message
// layout is the library's (row i of means is means[3i..3i+2]), so conversion is a copy.

#include <string>

#include "agdds/msg/map.h"
#include "agdds/splat/gaussian_map.hpp"

namespace agdds::msg_convert {

/// Empty string when the message's arrays agree with num_gaussians and every value is finite,
/// else the reason (which array, how many values, which index is not finite).
std::string validate_gaussian_map(const msg::GaussianMap& m);

/// The map in the message. Precondition (throws std::invalid_argument with the reason):
/// validate_gaussian_map(m) is empty.
splat::GaussianMap to_splat_map(const msg::GaussianMap& m);

/// Writes num_gaussians and the five parameter arrays of `map` into `out` (header, ids, version
/// and bookkeeping fields are left to the caller).
void fill_map_arrays(const splat::GaussianMap& map, msg::GaussianMap& out);

}  // namespace agdds::msg_convert
