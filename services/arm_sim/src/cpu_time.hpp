#pragma once
// Internal: process CPU time, for the CPU-second figures that settling, trials and motions report.

#include <ctime>

namespace agdds::arm_sim {

inline double cpu_seconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

}  // namespace agdds::arm_sim
