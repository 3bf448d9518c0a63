#pragma once
// The diagonal Fisher (Gauss-Newton) information of rendered depth over the Gaussian means, per
// view (H_v) and summed over the captured views (H_D). See docs/splatting.md.

#include <Eigen/Core>

namespace agdds::splat {

/// Row i holds (H_x, H_y, H_z) of Gaussian i's world mean, in 1/m^2 times the squared unit of the
/// rendered channel (m^2 for depth), i.e. sum over pixels of (d D_p / d mu_i)^2.
struct FisherDiagonal {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> means;

  int size() const { return static_cast<int>(means.rows()); }
  void set_zero(int n) { means.setZero(n, 3); }
};

/// What the per-view Fisher includes.
struct FisherSettings {
  /// Weight of the colour term sum_c sum_p (d rgb_c,p / d mu)^2 added to the depth term; 0 = depth only.
  double color_weight = 0.0;
};

/// H_D = sum over captured views of H_v, over a fixed set of Gaussians (reset it when the map is
/// pruned or densified: the rows are indexed by Gaussian).
class FisherAccumulator {
 public:
  explicit FisherAccumulator(int gaussian_count = 0) { reset(gaussian_count); }

  /// Forgets all views and sizes the total for gaussian_count Gaussians.
  void reset(int gaussian_count);
  /// H_D += h_view. Precondition: h_view.size() == total().size() (throws std::invalid_argument).
  void add_view(const FisherDiagonal& h_view);

  const FisherDiagonal& total() const { return total_; }
  int view_count() const { return view_count_; }

 private:
  FisherDiagonal total_;
  int view_count_ = 0;
};

}  // namespace agdds::splat
