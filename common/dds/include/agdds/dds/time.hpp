#pragma once
// Clocks: wall-clock stamps for messages, a monotonic clock for latencies and timeouts.

#include <cstdint>

#include "agdds/msg/common.h"

namespace agdds::dds {

/// Current wall-clock time as a message stamp.
msg::Stamp now_stamp();

/// Nanoseconds of CLOCK_MONOTONIC (comparable between processes on one host).
int64_t monotonic_ns();

/// Seconds of a stamp as a double.
double to_seconds(const msg::Stamp& s);

}  // namespace agdds::dds
