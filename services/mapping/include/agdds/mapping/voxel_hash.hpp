#pragma once
// A small open-addressing hash from integer voxel coordinates to a dense index 0, 1, 2, ... in
// order of first insertion (so anything built on it is deterministic for a given point order).

#include <cstdint>
#include <vector>

namespace agdds::mapping {

class VoxelHash {
 public:
  /// Coordinates must lie in [-kCoordinateLimit, kCoordinateLimit) on every axis (21 bits each).
  static constexpr std::int64_t kCoordinateLimit = std::int64_t(1) << 20;

  /// Index of voxel (x, y, z), inserting it with the next free index if new.
  /// Precondition (throws std::out_of_range): coordinates within kCoordinateLimit.
  int find_or_insert(std::int64_t x, std::int64_t y, std::int64_t z);
  /// Index of voxel (x, y, z), or -1 if it was never inserted (or out of range).
  int find(std::int64_t x, std::int64_t y, std::int64_t z) const;

  /// Distinct voxels inserted.
  int size() const { return count_; }
  void clear();

 private:
  static bool pack(std::int64_t x, std::int64_t y, std::int64_t z, std::uint64_t& key);
  void grow();

  std::vector<std::uint64_t> keys_;  // packed coordinates + 1 (0 = empty slot)
  std::vector<int> values_;
  int count_ = 0;
};

}  // namespace agdds::mapping
