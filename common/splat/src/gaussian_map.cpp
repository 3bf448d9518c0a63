#include "agdds/splat/gaussian_map.hpp"

#include <sstream>

namespace agdds::splat {

template <typename Scalar>
void GaussianMapT<Scalar>::resize(int n) {
  means.resize(n, 3);
  log_scales.resize(n);
  opacity_logits.resize(n);
  colors.resize(n, 3);
  target_logits.resize(n);
}

template <typename Scalar>
void GaussianMapT<Scalar>::set_zero(int n) {
  means.setZero(n, 3);
  log_scales.setZero(n);
  opacity_logits.setZero(n);
  colors.setZero(n, 3);
  target_logits.setZero(n);
}

template <typename Scalar>
std::string GaussianMapT<Scalar>::validate() const {
  if (std::string why = validate_sizes(); !why.empty()) return why;
  if (!means.allFinite() || !log_scales.allFinite() || !opacity_logits.allFinite() || !colors.allFinite() ||
      !target_logits.allFinite())
    return "non-finite parameter";
  return {};
}

template <typename Scalar>
std::string GaussianMapT<Scalar>::validate_sizes() const {
  // Called on every render: the common (valid) path must not allocate.
  const Eigen::Index n = means.rows();
  if (log_scales.size() != n || opacity_logits.size() != n || colors.rows() != n || target_logits.size() != n) {
    std::ostringstream why;
    why << "members have different row counts (means " << n << ", log_scales " << log_scales.size()
        << ", opacity_logits " << opacity_logits.size() << ", colors " << colors.rows() << ", target_logits "
        << target_logits.size() << ")";
    return why.str();
  }
  return {};
}

template struct GaussianMapT<float>;
template struct GaussianMapT<double>;

}  // namespace agdds::splat
