#pragma once
// The scene representation: isotropic 3D Gaussians with SH degree-0 colour and a target logit,
// stored as a struct of arrays so each parameter kind is one contiguous block (what an optimiser
// and the Fisher diagonal index into).

#include <Eigen/Core>
#include <cmath>
#include <string>

namespace agdds::splat {

/// SH degree-0 basis constant: rgb = max(0, 0.5 + kShC0 * f_dc).
inline constexpr double kShC0 = 0.28209479177387814;

/// N Gaussians in the world frame. Row i of every member is Gaussian i.
/// Scalar is float for production; double exists for finite-difference tests.
template <typename Scalar>
struct GaussianMapT {
  using Matrix3 = Eigen::Matrix<Scalar, Eigen::Dynamic, 3, Eigen::RowMajor>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  Matrix3 means;          ///< world-frame centres, metres
  Vector log_scales;      ///< natural log of the isotropic standard deviation (metres)
  Vector opacity_logits;  ///< opacity = sigmoid(logit)
  Matrix3 colors;         ///< SH degree-0 (DC) coefficient per channel, rgb = max(0, 0.5 + kShC0 f)
  Vector target_logits;   ///< probability of belonging to the target object = sigmoid(logit)

  int size() const { return static_cast<int>(means.rows()); }

  /// Resizes every member to n rows; contents are unspecified afterwards.
  void resize(int n);
  /// Resizes to n rows and sets every entry to zero (the shape of a gradient).
  void set_zero(int n);
  /// Empty string when all members have the same row count and finite entries, else the reason.
  std::string validate() const;
  /// validate() without the finiteness scan: empty when every member has the same row count.
  std::string validate_sizes() const;
  /// Whether every parameter of Gaussian i is finite (i in [0, size())).
  bool finite_row(int i) const {
    return std::isfinite(means(i, 0)) && std::isfinite(means(i, 1)) && std::isfinite(means(i, 2)) &&
           std::isfinite(log_scales[i]) && std::isfinite(opacity_logits[i]) && std::isfinite(colors(i, 0)) &&
           std::isfinite(colors(i, 1)) && std::isfinite(colors(i, 2)) && std::isfinite(target_logits[i]);
  }

  /// The same map converted to another scalar type.
  template <typename Other>
  GaussianMapT<Other> cast() const {
    GaussianMapT<Other> m;
    m.means = means.template cast<Other>();
    m.log_scales = log_scales.template cast<Other>();
    m.opacity_logits = opacity_logits.template cast<Other>();
    m.colors = colors.template cast<Other>();
    m.target_logits = target_logits.template cast<Other>();
    return m;
  }
};

using GaussianMap = GaussianMapT<float>;
/// A gradient has the shape of the map: entry (i, k) is dL / d(parameter (i, k)).
template <typename Scalar>
using GaussianGradientT = GaussianMapT<Scalar>;
using GaussianGradient = GaussianGradientT<float>;

extern template struct GaussianMapT<float>;
extern template struct GaussianMapT<double>;

}  // namespace agdds::splat
