#include <gtest/gtest.h>

#include <stdexcept>

#include "agdds/mapping/voxel_hash.hpp"

namespace agdds::mapping {
namespace {

TEST(VoxelHash, IndicesInInsertionOrderAndFind) {
  VoxelHash h;
  EXPECT_EQ(h.find(0, 0, 0), -1);
  EXPECT_EQ(h.find_or_insert(0, 0, 0), 0);
  EXPECT_EQ(h.find_or_insert(-1, 0, 0), 1);
  EXPECT_EQ(h.find_or_insert(0, -1, 0), 2);
  EXPECT_EQ(h.find_or_insert(0, 0, -1), 3);
  EXPECT_EQ(h.find_or_insert(-1, 0, 0), 1);
  EXPECT_EQ(h.size(), 4);
  EXPECT_EQ(h.find(0, -1, 0), 2);
  EXPECT_EQ(h.find(1, 1, 1), -1);
  h.clear();
  EXPECT_EQ(h.size(), 0);
  EXPECT_EQ(h.find(0, 0, 0), -1);
}

TEST(VoxelHash, GrowsAndKeepsEveryEntry) {
  VoxelHash h;
  int next = 0;
  for (int x = -20; x < 20; ++x)
    for (int y = -10; y < 10; ++y)
      for (int z = 0; z < 5; ++z) ASSERT_EQ(h.find_or_insert(x * 1000, y, z - 2), next++);
  EXPECT_EQ(h.size(), 4000);
  next = 0;
  for (int x = -20; x < 20; ++x)
    for (int y = -10; y < 10; ++y)
      for (int z = 0; z < 5; ++z) ASSERT_EQ(h.find(x * 1000, y, z - 2), next++);
}

TEST(VoxelHash, CoordinateRangeIsChecked) {
  VoxelHash h;
  const auto L = VoxelHash::kCoordinateLimit;
  EXPECT_EQ(h.find_or_insert(-L, L - 1, 0), 0);
  EXPECT_THROW(h.find_or_insert(L, 0, 0), std::out_of_range);
  EXPECT_THROW(h.find_or_insert(0, 0, -L - 1), std::out_of_range);
  EXPECT_EQ(h.find(L, 0, 0), -1);
}

}  // namespace
}  // namespace agdds::mapping
