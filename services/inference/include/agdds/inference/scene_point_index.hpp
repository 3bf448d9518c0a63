#pragma once
// A uniform grid over the scene points, built once per ScenePoints, so that the model's kernel
// densities at a query point visit only the 5 x 5 x 5 cells around it (cell size = half the
// largest kernel cutoff). Points are stored cell by cell for locality, with their column in
// ScenePoints.

#include <algorithm>
#include <cmath>
#include <vector>

#include "agdds/inference/scene_points.hpp"

namespace agdds::inference {

/// Which of the two point sets of ScenePoints.
enum class PointSet { kTarget = 0, kBackground = 1 };

class ScenePointIndex {
 public:
  /// Indexes both point sets of `points` with cells of `cell_size_m` (= half the largest radius
  /// that for_each_near will be asked for).
  /// Preconditions (std::invalid_argument): cell_size_m > 0 and finite; every point finite.
  /// Either set may be empty. The grid covers the bounding box of all points; when that would
  /// need more than 2^21 cells the cells are enlarged (still correct, only slower).
  ScenePointIndex(const ScenePoints& points, double cell_size_m);

  /// Calls visit(column, point, d2) for every point of `set` with |point - q|^2 < cutoff2_m2, where
  /// column is its column in ScenePoints. Precondition: cutoff2 <= (2 cell_size)^2 (not checked inside).
  /// Visits in a fixed order (cell by cell, then storage order), so sums are reproducible.
  template <typename Visit>
  void for_each_near(PointSet set, const Eigen::Vector3d& q, double cutoff2_m2, Visit&& visit) const {
    const Grid& g = grids_[static_cast<int>(set)];
    if (g.columns.empty()) return;
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      const double c = (q(a) - origin_(a)) / cell_size_m_;
      if (!(c > -2.0 && c < dims_[a] + 2.0)) return;  // also rejects NaN
      const int ci = static_cast<int>(std::floor(c));
      lo[a] = std::max(ci - 2, 0);
      hi[a] = std::min(ci + 2, dims_[a] - 1);
      if (lo[a] > hi[a]) return;
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y) {
        const int row = (z * dims_[1] + y) * dims_[0];
        const int begin = g.cell_start[row + lo[0]], end = g.cell_start[row + hi[0] + 1];
        for (int k = begin; k < end; ++k) {
          const Eigen::Vector3d p = g.points.col(k);
          const double d2 = (p - q).squaredNorm();
          if (d2 < cutoff2_m2) visit(g.columns[k], p, d2);
        }
      }
  }

  double cell_size_m() const { return cell_size_m_; }
  /// ScenePoints::centre_world of the indexed points.
  const Eigen::Vector3d& centre_world() const { return centre_world_; }
  int point_count(PointSet set) const { return static_cast<int>(grids_[static_cast<int>(set)].columns.size()); }

 private:
  struct Grid {
    Eigen::Matrix3Xd points;       // cell-ordered copies
    std::vector<int> columns;      // column in ScenePoints of each stored point
    std::vector<int> cell_start;   // cells + 1 offsets into points
  };
  double cell_size_m_ = 0.0;
  Eigen::Vector3d centre_world_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  int dims_[3] = {1, 1, 1};
  Grid grids_[2];
};

}  // namespace agdds::inference
