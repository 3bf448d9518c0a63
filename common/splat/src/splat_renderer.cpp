#include "agdds/splat/splat_renderer.hpp"

#include <array>
#include <atomic>
#include <cstdlib>
#include <type_traits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "projection.hpp"
#include "rasterization.hpp"
#include "tile_binning.hpp"

namespace agdds::splat {

namespace {
/// Gaussians per projection task: large enough to amortise dispatch, small enough to balance.
constexpr int kGaussiansPerTask = 2048;

int task_count_for(int n) { return (n + kGaussiansPerTask - 1) / kGaussiansPerTask; }

detail::LanePath choose_lane_path(SimdLanes lanes) {
  if (lanes == SimdLanes::kBaseline || !detail::avx2_available()) return detail::LanePath::kBaseline;
  const char* env = std::getenv("AGDDS_SPLAT_LANES");
  if (env != nullptr && std::string(env) == "baseline") return detail::LanePath::kBaseline;
  return detail::LanePath::kAvx2;
}

bool same_intrinsics(const camera::PinholeCamera& a, const camera::PinholeCamera& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx &&
         a.cy == b.cy && a.near_m == b.near_m && a.far_m == b.far_m;
}
}  // namespace

template <typename Scalar>
struct SplatRendererT<Scalar>::Workspace {
  detail::CameraView<Scalar> cam{};
  std::vector<detail::ProjectedSplat<Scalar>> splats;  // one per Gaussian, visible or not
  detail::TileBins bins;
  detail::PixelState<Scalar> state;
  std::vector<long long> tile_blends;
  std::vector<detail::SplatGradient<Scalar>> slots;  // one per (splat, tile) pair
  std::vector<Eigen::Matrix<Scalar, 3, 6>> mean_maps;
  std::vector<std::array<Scalar, 3>> fisher_slots;
  RenderImagesT<Scalar> fisher_images;
  camera::PinholeCamera validated_camera;
  bool has_validated_camera = false;
  int width = 0, height = 0;
  int map_size = -1;  // -1 until the first render
  detail::LanePath lanes = detail::LanePath::kBaseline;
};

template <typename Scalar>
SplatRendererT<Scalar>::SplatRendererT(const RenderSettings& settings)
    : ws_(std::make_unique<Workspace>()), pool_(settings.thread_count) {
  if constexpr (std::is_same_v<Scalar, float>) ws_->lanes = choose_lane_path(settings.lanes);
}

template <typename Scalar>
const char* SplatRendererT<Scalar>::lane_path() const {
  return ws_->lanes == detail::LanePath::kAvx2 ? "avx2" : "baseline";
}

template <typename Scalar>
SplatRendererT<Scalar>::~SplatRendererT() = default;

template <typename Scalar>
long long SplatRendererT<Scalar>::last_blend_count() const {
  return std::accumulate(ws_->tile_blends.begin(), ws_->tile_blends.end(), 0LL);
}

template <typename Scalar>
void SplatRendererT<Scalar>::render(const GaussianMapT<Scalar>& map, const camera::PinholeCamera& camera,
                                    const geometry::Pose& world_T_camera, RenderImagesT<Scalar>& out) {
  Workspace& ws = *ws_;
  // PinholeCamera::validate formats through a string stream; check each new camera once so a
  // training loop over a few views stays allocation-free.
  if (!ws.has_validated_camera || !same_intrinsics(camera, ws.validated_camera)) {
    if (const std::string why = camera.validate(); !why.empty())
      throw std::invalid_argument("SplatRenderer::render: camera: " + why);
    ws.validated_camera = camera;
    ws.has_validated_camera = true;
  }
  // Sizes here; finiteness row by row in the projection's tasks (a serial scan of every value
  // before them cost about 1 % of a training step's CPU, all on one core).
  if (const std::string why = map.validate_sizes(); !why.empty())
    throw std::invalid_argument("SplatRenderer::render: map: " + why);
  const int n = map.size();
  ws.cam = detail::make_camera_view<Scalar>(camera, world_T_camera);
  ws.width = camera.width;
  ws.height = camera.height;
  ws.map_size = n;

  ws.splats.resize(n);
  std::atomic<bool> non_finite{false};
  pool_.parallel_for(task_count_for(n), [&](int task, int) {
    const int end = std::min(n, (task + 1) * kGaussiansPerTask);
    bool finite = true;
    for (int i = task * kGaussiansPerTask; i < end; ++i) {
      if (map.finite_row(i)) {
        detail::project_gaussian(map, i, ws.cam, ws.splats[i]);
      } else {
        ws.splats[i].visible = false;
        finite = false;
      }
    }
    if (!finite) non_finite.store(true, std::memory_order_relaxed);
  });
  if (non_finite.load()) {
    ws.map_size = -1;  // nothing for backward() to use
    throw std::invalid_argument("SplatRenderer::render: map: non-finite parameter");
  }

  detail::bin_splats_to_tiles(ws.splats, ws.width, ws.height, ws.bins);

  out.resize_zero(ws.width, ws.height);
  ws.state.resize(ws.width * ws.height);
  ws.tile_blends.assign(ws.bins.tile_count(), 0);
  pool_.parallel_for(ws.bins.tile_count(), [&](int tile, int) {
    ws.tile_blends[tile] = detail::rasterize_tile_forward(ws.lanes, tile, ws.splats, ws.bins, out, ws.state);
  });
}

template <typename Scalar>
void SplatRendererT<Scalar>::backward(const GaussianMapT<Scalar>& map, const RenderImagesT<Scalar>& dL_dimages,
                                      GaussianGradientT<Scalar>& grad) {
  Workspace& ws = *ws_;
  if (ws.map_size < 0) throw std::invalid_argument("SplatRenderer::backward: no render() before it");
  if (map.size() != ws.map_size)
    throw std::invalid_argument("SplatRenderer::backward: map has " + std::to_string(map.size()) +
                                " Gaussians, the last render had " + std::to_string(ws.map_size));
  if (dL_dimages.width != ws.width || dL_dimages.height != ws.height)
    throw std::invalid_argument("SplatRenderer::backward: gradient images are not the size of the last render");
  const size_t pixels = static_cast<size_t>(ws.width) * ws.height;
  auto sized = [&](size_t got, size_t per_pixel) { return got == 0 || got == per_pixel * pixels; };
  if (!sized(dL_dimages.rgb.size(), 3) || !sized(dL_dimages.depth_m.size(), 1) ||
      !sized(dL_dimages.alpha.size(), 1) || !sized(dL_dimages.target.size(), 1))
    throw std::invalid_argument("SplatRenderer::backward: a gradient channel is neither empty nor full-size");

  ws.slots.resize(ws.bins.slot_count);
  pool_.parallel_for(ws.bins.tile_count(), [&](int tile, int) {
    detail::rasterize_tile_backward(ws.lanes, tile, ws.splats, ws.bins, ws.state, dL_dimages, ws.slots);
  });

  // Each Gaussian sums its own contiguous slots in a fixed order: no races, and the result does
  // not depend on the thread count or on which thread ran which tile.
  const int n = ws.map_size;
  grad.set_zero(n);
  pool_.parallel_for(task_count_for(n), [&](int task, int) {
    const int end = std::min(n, (task + 1) * kGaussiansPerTask);
    for (int i = task * kGaussiansPerTask; i < end; ++i) {
      const detail::ProjectedSplat<Scalar>& s = ws.splats[i];
      if (!s.visible) continue;
      detail::SplatGradient<Scalar> g;
      g.set_zero();
      const int count = (s.tx1 - s.tx0) * (s.ty1 - s.ty0);
      for (int k = 0; k < count; ++k) g.add(ws.slots[s.slot_offset + k]);
      detail::project_gaussian_backward(map, i, ws.cam, g, grad);
    }
  });
}

template <typename Scalar>
void SplatRendererT<Scalar>::fisher_means(const GaussianMapT<Scalar>& map, const camera::PinholeCamera& camera,
                                          const geometry::Pose& world_T_camera, const FisherSettings& settings,
                                          FisherDiagonal& out) {
  if (!(settings.color_weight >= 0.0))
    throw std::invalid_argument("SplatRenderer::fisher_means: color_weight must be >= 0");
  Workspace& ws = *ws_;
  render(map, camera, world_T_camera, ws.fisher_images);
  const int n = ws.map_size;
  ws.mean_maps.resize(n);
  pool_.parallel_for(task_count_for(n), [&](int task, int) {
    const int end = std::min(n, (task + 1) * kGaussiansPerTask);
    for (int i = task * kGaussiansPerTask; i < end; ++i)
      if (ws.splats[i].visible) ws.mean_maps[i] = detail::mean_gradient_map(map, i, ws.cam);
  });

  ws.fisher_slots.resize(ws.bins.slot_count);
  const Scalar color_weight = static_cast<Scalar>(settings.color_weight);
  pool_.parallel_for(ws.bins.tile_count(), [&](int tile, int) {
    detail::rasterize_tile_fisher(ws.lanes, tile, ws.splats, ws.bins, ws.state, ws.width, ws.height, ws.mean_maps,
                                  color_weight, ws.fisher_slots);
  });

  out.set_zero(n);
  pool_.parallel_for(task_count_for(n), [&](int task, int) {
    const int end = std::min(n, (task + 1) * kGaussiansPerTask);
    for (int i = task * kGaussiansPerTask; i < end; ++i) {
      const detail::ProjectedSplat<Scalar>& s = ws.splats[i];
      if (!s.visible) continue;
      const int count = (s.tx1 - s.tx0) * (s.ty1 - s.ty0);
      double h[3] = {0, 0, 0};
      for (int k = 0; k < count; ++k)
        for (int c = 0; c < 3; ++c) h[c] += static_cast<double>(ws.fisher_slots[s.slot_offset + k][c]);
      out.means.row(i) << h[0], h[1], h[2];
    }
  });
}

template class SplatRendererT<float>;
template class SplatRendererT<double>;

}  // namespace agdds::splat
