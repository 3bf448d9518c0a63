#include "agdds/mapping/voxel_hash.hpp"

#include <stdexcept>
#include <string>

namespace agdds::mapping {
namespace {

std::uint64_t mix(std::uint64_t k) {  // splitmix64 finaliser
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ULL;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebULL;
  k ^= k >> 31;
  return k;
}

}  // namespace

bool VoxelHash::pack(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t& key) {
  const std::int64_t L = kCoordinateLimit;
  if (x < -L || x >= L || y < -L || y >= L || z < -L || z >= L) return false;
  const auto u = [L](std::int64_t c) { return static_cast<std::uint64_t>(c + L); };  // 21 bits
  key = ((u(x) << 42) | (u(y) << 21) | u(z)) + 1;  // +1 keeps 0 free as the empty marker
  return true;
}

void VoxelHash::clear() {
  keys_.clear();
  values_.clear();
  count_ = 0;
}

void VoxelHash::grow() {
  std::vector<std::uint64_t> old_keys = std::move(keys_);
  std::vector<int> old_values = std::move(values_);
  const std::size_t cap = old_keys.empty() ? 1024 : 2 * old_keys.size();
  keys_.assign(cap, 0);
  values_.assign(cap, -1);
  const std::size_t mask = cap - 1;
  for (std::size_t i = 0; i < old_keys.size(); ++i) {
    if (old_keys[i] == 0) continue;
    std::size_t s = mix(old_keys[i]) & mask;
    while (keys_[s] != 0) s = (s + 1) & mask;
    keys_[s] = old_keys[i];
    values_[s] = old_values[i];
  }
}

int VoxelHash::find_or_insert(std::int64_t x, std::int64_t y, std::int64_t z) {
  std::uint64_t key = 0;
  if (!pack(x, y, z, key))
    throw std::out_of_range("VoxelHash: voxel (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
                            std::to_string(z) + ") is outside +-2^20 (voxel too small for the extent?)");
  if (2 * static_cast<std::size_t>(count_ + 1) > keys_.size()) grow();  // load factor <= 1/2
  const std::size_t mask = keys_.size() - 1;
  std::size_t s = mix(key) & mask;
  while (keys_[s] != 0) {
    if (keys_[s] == key) return values_[s];
    s = (s + 1) & mask;
  }
  keys_[s] = key;
  values_[s] = count_;
  return count_++;
}

int VoxelHash::find(std::int64_t x, std::int64_t y, std::int64_t z) const {
  std::uint64_t key = 0;
  if (keys_.empty() || !pack(x, y, z, key)) return -1;
  const std::size_t mask = keys_.size() - 1;
  std::size_t s = mix(key) & mask;
  while (keys_[s] != 0) {
    if (keys_[s] == key) return values_[s];
    s = (s + 1) & mask;
  }
  return -1;
}

}  // namespace agdds::mapping
