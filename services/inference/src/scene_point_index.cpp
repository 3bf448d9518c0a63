#include "agdds/inference/scene_point_index.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace agdds::inference {

ScenePointIndex::ScenePointIndex(const ScenePoints& points, double cell_size_m) {
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m))
    throw std::invalid_argument("ScenePointIndex: cell_size_m must be finite and > 0");
  if (!points.centre_world.allFinite()) throw std::invalid_argument("ScenePointIndex: centre_world is not finite");
  centre_world_ = points.centre_world;
  const Eigen::Matrix3Xd* sets[2] = {&points.target, &points.background};
  const char* names[2] = {"target", "background"};
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (int s = 0; s < 2; ++s) {
    if (!sets[s]->allFinite())
      throw std::invalid_argument(std::string("ScenePointIndex: a ") + names[s] + " point is not finite");
    for (Eigen::Index i = 0; i < sets[s]->cols(); ++i) {
      lo = lo.cwiseMin(sets[s]->col(i));
      hi = hi.cwiseMax(sets[s]->col(i));
    }
  }
  if (!(lo.x() <= hi.x())) lo = hi = Eigen::Vector3d::Zero();  // no points at all
  cell_size_m_ = cell_size_m;
  auto cells_for = [&](double cell) {  // in double: far-apart points must not overflow an int
    double total = 1.0;
    for (int a = 0; a < 3; ++a) total *= std::floor((hi(a) - lo(a)) / cell) + 1.0;
    return total;
  };
  while (cells_for(cell_size_m_) > double(1L << 21)) cell_size_m_ *= 2.0;
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>(std::floor((hi(a) - lo(a)) / cell_size_m_)) + 1;
  origin_ = lo;
  const int cells = dims_[0] * dims_[1] * dims_[2];
  for (int s = 0; s < 2; ++s) {
    const Eigen::Matrix3Xd& P = *sets[s];
    const int n = static_cast<int>(P.cols());
    std::vector<int> cell_of(n);
    Grid& g = grids_[s];
    g.cell_start.assign(cells + 1, 0);
    for (int i = 0; i < n; ++i) {
      int c[3];
      for (int a = 0; a < 3; ++a)
        c[a] = std::min(dims_[a] - 1, static_cast<int>(std::floor((P(a, i) - origin_(a)) / cell_size_m_)));
      cell_of[i] = (c[2] * dims_[1] + c[1]) * dims_[0] + c[0];
      ++g.cell_start[cell_of[i] + 1];
    }
    for (int c = 0; c < cells; ++c) g.cell_start[c + 1] += g.cell_start[c];
    std::vector<int> fill(g.cell_start.begin(), g.cell_start.end() - 1);
    g.points.resize(3, n);
    g.columns.resize(n);
    for (int i = 0; i < n; ++i) {  // stable: points keep their column order inside a cell
      const int k = fill[cell_of[i]]++;
      g.points.col(k) = P.col(i);
      g.columns[k] = i;
    }
  }
}

}  // namespace agdds::inference
