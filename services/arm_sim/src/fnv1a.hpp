#pragma once
// Internal: FNV-1a 64, the hash of exact bytes behind scene pose hashes and settled-scene keys.

#include <cstddef>
#include <cstdint>
#include <string>

namespace agdds::arm_sim {

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void mix(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  }
  template <class T>
  void mix_value(const T& v) {
    mix(&v, sizeof v);
  }
  void mix_string(const std::string& s) { mix(s.data(), s.size() + 1); }  // with its terminator
};

}  // namespace agdds::arm_sim
