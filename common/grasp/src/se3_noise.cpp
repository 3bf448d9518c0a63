#include "agdds/grasp/se3_noise.hpp"

#include <cmath>
#include <stdexcept>

namespace agdds::grasp {
namespace {
// Box-Muller from two 53-bit uniforms: the same numbers on every standard library, unlike
// std::normal_distribution, whose algorithm is implementation-defined.
double standard_normal(std::mt19937_64& rng) {
  const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  const double u2 = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}
}  // namespace

std::uint64_t sample_stream_seed(std::uint64_t seed, std::uint64_t index) {
  auto mix = [](std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  return mix(mix(seed) ^ (index * 0xd1b54a32d192ed03ULL + 1));
}

Vector6d standard_normal6(std::mt19937_64& rng) {
  Vector6d n;
  for (int i = 0; i < 6; ++i) n(i) = standard_normal(rng);
  return n;
}

Eigen::Matrix3d uniform_rotation(std::mt19937_64& rng) {
  Eigen::Quaterniond q;
  double norm = 0.0;
  do {
    q = Eigen::Quaterniond(standard_normal(rng), standard_normal(rng), standard_normal(rng), standard_normal(rng));
    norm = q.norm();
  } while (norm < 1e-6);
  q.coeffs() /= norm;
  return q.toRotationMatrix();
}

Pose perturb_grasp(const Pose& g, double sigma_rotation_rad, double sigma_translation_m, std::mt19937_64& rng) {
  if (!(sigma_rotation_rad >= 0.0) || !std::isfinite(sigma_rotation_rad))
    throw std::invalid_argument("perturb_grasp: sigma_rotation_rad must be finite and >= 0");
  if (!(sigma_translation_m >= 0.0) || !std::isfinite(sigma_translation_m))
    throw std::invalid_argument("perturb_grasp: sigma_translation_m must be finite and >= 0");
  const Vector6d n = standard_normal6(rng);
  Pose out = Pose::Identity();
  out.linear() = geometry::so3_exp(sigma_rotation_rad * n.tail<3>()) * g.linear();
  out.translation() = g.translation() + sigma_translation_m * n.head<3>();
  return out;
}

}  // namespace agdds::grasp
