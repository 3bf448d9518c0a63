#include "agdds/views/candidate_views.hpp"

#include <cmath>
#include <stdexcept>

namespace agdds::views {

geometry::Pose sphere_view(const Eigen::Vector3d& centre, double radius_m, double polar_rad, double azimuth_rad) {
  const Eigen::Vector3d dir(std::sin(polar_rad) * std::cos(azimuth_rad), std::sin(polar_rad) * std::sin(azimuth_rad),
                            std::cos(polar_rad));
  // Straight above, "up" in the image is ill-defined: use the direction away from the robot.
  const Eigen::Vector3d up = polar_rad < 1e-3 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  return geometry::look_at(centre + radius_m * dir, centre, up);
}

std::vector<geometry::Pose> fixed_views(const Eigen::Vector3d& centre, double radius_m, double polar_rad,
                                        const std::vector<double>& azimuths_rad) {
  std::vector<geometry::Pose> out;
  for (double a : azimuths_rad) out.push_back(sphere_view(centre, radius_m, polar_rad, a));
  return out;
}

std::vector<geometry::Pose> episode_fixed_views(const Eigen::Vector3d& centre, int count, double radius_m,
                                                double polar_rad) {
  if (count < 1) throw std::invalid_argument("episode_fixed_views: count must be >= 1");
  std::vector<double> azimuths;
  for (int k = 0; k < count; ++k) azimuths.push_back(M_PI / 2 + (count > 1 ? k * M_PI / (count - 1) : M_PI / 2));
  return fixed_views(centre, radius_m, polar_rad, azimuths);
}

std::vector<geometry::Pose> sample_candidate_views(const Eigen::Vector3d& centre, int count, std::mt19937& rng) {
  std::uniform_real_distribution<double> radius(0.3, 0.5), polar(0.0, M_PI / 3), azimuth(M_PI / 8, 15 * M_PI / 8);
  std::vector<geometry::Pose> out;
  for (int i = 0; i < count; ++i) {
    const double r = radius(rng), p = polar(rng), a = azimuth(rng);
    out.push_back(sphere_view(centre, r, p, a));
  }
  return out;
}

}  // namespace agdds::views
