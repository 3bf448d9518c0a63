#pragma once
// Stage 2 of the splatting pipeline: bin the visible splats into 16x16-pixel tiles, each tile's
// list sorted front to back by camera depth. Not differentiable (it only decides the order and
// which splats a tile looks at), so it has no backward. Internal to agdds_splat.

#include <cstdint>
#include <vector>

#include "projection.hpp"

namespace agdds::splat::detail {

/// Per-tile, depth-sorted lists of splat indices. Buffers keep their capacity between calls.
struct TileBins {
  int tiles_x = 0, tiles_y = 0;
  std::vector<int> tile_offsets;  ///< tile t's list is entries[tile_offsets[t], tile_offsets[t + 1])
  std::vector<int> entries;       ///< splat indices
  int slot_count = 0;             ///< sum over visible splats of their tile-box areas

  // Scratch of the depth sort.
  std::vector<uint32_t> keys, keys_tmp;
  std::vector<int> order, order_tmp;
  std::vector<int> cursor;

  int tile_count() const { return tiles_x * tiles_y; }
};

/// Sorts the visible splats by depth (stable, so equal depths keep index order), assigns each its
/// slot_offset, and fills the tile lists. Deterministic for a given input.
template <typename Scalar>
void bin_splats_to_tiles(std::vector<ProjectedSplat<Scalar>>& splats, int width, int height, TileBins& bins);

}  // namespace agdds::splat::detail
