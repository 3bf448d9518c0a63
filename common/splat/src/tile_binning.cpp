#include "tile_binning.hpp"

#include <cstring>

namespace agdds::splat::detail {

namespace {

/// Stable LSD radix sort of (key, value) pairs on 32-bit keys, three passes of 11 bits.
void radix_sort(std::vector<uint32_t>& keys, std::vector<int>& values, std::vector<uint32_t>& keys_tmp,
                std::vector<int>& values_tmp) {
  const size_t n = keys.size();
  keys_tmp.resize(n);
  values_tmp.resize(n);
  for (int shift = 0; shift < 32; shift += 11) {
    size_t count[2049] = {};
    for (size_t i = 0; i < n; ++i) ++count[((keys[i] >> shift) & 2047u) + 1];
    for (int b = 0; b < 2048; ++b) count[b + 1] += count[b];
    for (size_t i = 0; i < n; ++i) {
      const size_t dst = count[(keys[i] >> shift) & 2047u]++;
      keys_tmp[dst] = keys[i];
      values_tmp[dst] = values[i];
    }
    keys.swap(keys_tmp);
    values.swap(values_tmp);
  }
}

}  // namespace

template <typename Scalar>
void bin_splats_to_tiles(std::vector<ProjectedSplat<Scalar>>& splats, int width, int height, TileBins& bins) {
  bins.tiles_x = (width + kTileSize - 1) / kTileSize;
  bins.tiles_y = (height + kTileSize - 1) / kTileSize;
  const int tile_count = bins.tile_count();

  bins.keys.clear();
  bins.order.clear();
  int slots = 0;
  for (int i = 0; i < static_cast<int>(splats.size()); ++i) {
    ProjectedSplat<Scalar>& s = splats[i];
    if (!s.visible) continue;
    s.slot_offset = slots;
    slots += (s.tx1 - s.tx0) * (s.ty1 - s.ty0);
    // Depth > near > 0, so the IEEE bit pattern of the float depth orders like the depth.
    const float depth = static_cast<float>(s.depth_m);
    uint32_t key;
    std::memcpy(&key, &depth, sizeof key);
    bins.keys.push_back(key);
    bins.order.push_back(i);
  }
  bins.slot_count = slots;
  radix_sort(bins.keys, bins.order, bins.keys_tmp, bins.order_tmp);

  bins.tile_offsets.assign(tile_count + 1, 0);
  for (int i : bins.order) {
    const ProjectedSplat<Scalar>& s = splats[i];
    for (int ty = s.ty0; ty < s.ty1; ++ty)
      for (int tx = s.tx0; tx < s.tx1; ++tx) ++bins.tile_offsets[ty * bins.tiles_x + tx + 1];
  }
  for (int t = 0; t < tile_count; ++t) bins.tile_offsets[t + 1] += bins.tile_offsets[t];
  bins.entries.resize(bins.tile_offsets[tile_count]);
  bins.cursor.assign(bins.tile_offsets.begin(), bins.tile_offsets.end() - 1);
  // Scattering in depth order keeps every tile's list sorted front to back.
  for (int i : bins.order) {
    const ProjectedSplat<Scalar>& s = splats[i];
    for (int ty = s.ty0; ty < s.ty1; ++ty)
      for (int tx = s.tx0; tx < s.tx1; ++tx) bins.entries[bins.cursor[ty * bins.tiles_x + tx]++] = i;
  }
}

template void bin_splats_to_tiles<float>(std::vector<ProjectedSplat<float>>&, int, int, TileBins&);
template void bin_splats_to_tiles<double>(std::vector<ProjectedSplat<double>>&, int, int, TileBins&);

}  // namespace agdds::splat::detail
