#include "agdds/dds/time.hpp"

#include <chrono>
#include <ctime>

namespace agdds::dds {

msg::Stamp now_stamp() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  msg::Stamp s;
  s.sec(static_cast<int32_t>(ts.tv_sec));
  s.nanosec(static_cast<uint32_t>(ts.tv_nsec));
  return s;
}

int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

double to_seconds(const msg::Stamp& s) { return s.sec() + 1e-9 * s.nanosec(); }

}  // namespace agdds::dds
