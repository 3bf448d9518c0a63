#include "agdds/arm_sim/object_library.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace agdds::arm_sim {
namespace {

using robot::TriangleMesh;
using geometry::Pose;
using Profile = std::vector<Eigen::Vector2d>;

double uniform(std::mt19937& rng, double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }

Pose translation(double x, double y, double z) {
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

// Splits long profile segments so that lathed walls get triangles of similar size (about 1 cm),
// which elastic-foundation contact needs to keep meshes from passing through each other.
// How finely shapes are tessellated: fine for pictures and mass properties, coarse for contact
// (mesh-mesh contact tracking dominates settling time and grows with triangle counts).
struct Detail {
  int segments;
  double max_segment_m;
};
constexpr Detail kRenderDetail{18, 0.012};
constexpr Detail kContactDetail{10, 0.025};

Profile refine(const Profile& p, double max_segment_m) {
  Profile out{p.front()};
  for (size_t i = 1; i < p.size(); ++i) {
    const int n = std::max(1, static_cast<int>(std::ceil((p[i] - p[i - 1]).norm() / max_segment_m)));
    for (int k = 1; k <= n; ++k) out.push_back(p[i - 1] + (p[i] - p[i - 1]) * (double(k) / n));
  }
  return out;
}

TriangleMesh box_at(const Eigen::Vector3d& size, const Eigen::Vector3d& centre, const Detail& detail) {
  const int div = std::max(1, static_cast<int>(std::ceil(size.maxCoeff() / detail.max_segment_m)));
  TriangleMesh m;
  m.append(robot::make_box_mesh(size, div), translation(centre.x(), centre.y(), centre.z()));
  return m;
}

TriangleMesh shifted(const TriangleMesh& m, double dz) {
  TriangleMesh out;
  out.append(m, translation(0, 0, dz));
  return out;
}

std::vector<TriangleMesh> make_parts(ObjectFamily f, std::mt19937& rng, const Detail& detail) {
  const int kSeg = detail.segments;
  auto refine = [&detail](const Profile& p) { return ::agdds::arm_sim::refine(p, detail.max_segment_m); };
  auto box_at = [&detail](const Eigen::Vector3d& size, const Eigen::Vector3d& centre) {
    return ::agdds::arm_sim::box_at(size, centre, detail);
  };
  switch (f) {
    case ObjectFamily::kBox: {
      const Eigen::Vector3d s(uniform(rng, 0.025, 0.06), uniform(rng, 0.025, 0.06), uniform(rng, 0.025, 0.06));
      return {box_at(s, {0, 0, 0.5 * s.z()})};
    }
    case ObjectFamily::kCylinder: {
      const double r = uniform(rng, 0.013, 0.03), h = uniform(rng, 0.03, 0.08);
      return {robot::make_lathe_mesh(refine({{0, 0}, {r, 0}, {r, h}, {0, h}}), kSeg)};
    }
    case ObjectFamily::kSphere: {
      const double r = uniform(rng, 0.015, 0.03);
      return {shifted(robot::make_sphere_mesh(r, kSeg, kSeg / 2), r)};
    }
    case ObjectFamily::kCapsule: {
      const double r = uniform(rng, 0.012, 0.022), l = uniform(rng, 0.015, 0.04);
      return {shifted(robot::make_capsule_mesh(r, l, kSeg, kSeg / 2), r + 0.5 * l)};
    }
    case ObjectFamily::kEllipsoid: {
      const Eigen::Vector3d a(uniform(rng, 0.015, 0.035), uniform(rng, 0.012, 0.025), uniform(rng, 0.012, 0.025));
      return {shifted(robot::make_ellipsoid_mesh(a, kSeg, kSeg / 2), a.z())};
    }
    case ObjectFamily::kBottle: {
      const double R = uniform(rng, 0.016, 0.028), H = uniform(rng, 0.07, 0.11);
      return {robot::make_lathe_mesh(refine({{0, 0}, {0.9 * R, 0}, {R, 0.006}, {R, 0.6 * H}, {0.75 * R, 0.72 * H},
                                             {0.4 * R, 0.8 * H}, {0.4 * R, H - 0.004}, {0.3 * R, H}, {0, H}}),
                                     kSeg)};
    }
    case ObjectFamily::kMug: {
      const double R = uniform(rng, 0.018, 0.025), h = uniform(rng, 0.045, 0.075), t = 0.004;
      std::vector<TriangleMesh> parts{
          robot::make_lathe_mesh(refine({{0, 0}, {R, 0}, {R, h}, {R - t, h}, {R - t, t}, {0, t}}), kSeg)};
      const double reach = 0.018, bar = 0.007, w = 0.01;
      for (double z : {0.25 * h, 0.75 * h}) parts.push_back(box_at({reach, w, bar}, {R - 0.001 + 0.5 * reach, 0, z}));
      parts.push_back(box_at({bar, w, 0.5 * h - bar}, {R - 0.001 + reach - 0.5 * bar, 0, 0.5 * h}));
      return parts;
    }
    case ObjectFamily::kBowl: {
      const double Rt = uniform(rng, 0.028, 0.035), H = uniform(rng, 0.022, 0.035), t = 0.004, Rb = 0.55 * Rt;
      return {robot::make_lathe_mesh(refine({{0, 0}, {Rb, 0}, {0.85 * Rt, 0.45 * H}, {Rt, H}, {Rt - t, H},
                                             {0.85 * Rt - t, 0.45 * H + 0.5 * t}, {Rb - t, t}, {0, t}}),
                                     kSeg + 6)};
    }
    case ObjectFamily::kLBlock:
    case ObjectFamily::kTBlock: {
      const double a = uniform(rng, 0.04, 0.065), b = uniform(rng, 0.035, 0.06), t = uniform(rng, 0.015, 0.022),
                   d = uniform(rng, 0.015, 0.03);
      if (f == ObjectFamily::kLBlock) {
        // Bar along x and a leg along y from its left end, centred roughly on the origin.
        return {box_at({a, t, d}, {0, -0.5 * (b - t), 0.5 * d}), box_at({t, b - t, d}, {-0.5 * (a - t), 0.5 * t, 0.5 * d})};
      }
      return {box_at({a, t, d}, {0, 0.5 * (b - t), 0.5 * d}), box_at({t, b - t, d}, {0, -0.5 * t, 0.5 * d})};
    }
  }
  throw std::invalid_argument("make_object: unknown family");
}

}  // namespace

const char* family_name(ObjectFamily f) {
  static const char* names[] = {"box", "cylinder", "sphere", "capsule", "ellipsoid", "bottle", "mug", "bowl", "l_block", "t_block"};
  return names[static_cast<int>(f)];
}

void compute_mass_properties(const std::vector<TriangleMesh>& parts, double mass_kg, Eigen::Vector3d* com,
                             Eigen::Matrix3d* inertia) {
  // Divergence theorem over tetrahedra (origin, a, b, c): volume, first and second moments.
  double vol = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // integral of x x^T dV
  for (const auto& m : parts) {
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
      const double v = a.dot(b.cross(c)) / 6.0;
      vol += v;
      first += v * (a + b + c) / 4.0;
      const Eigen::Vector3d s = a + b + c;
      second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
  }
  if (!(vol > 0.0) || !(mass_kg > 0.0)) throw std::invalid_argument("compute_mass_properties: needs positive volume and mass");
  const double rho = mass_kg / vol;
  *com = first / vol;
  const Eigen::Matrix3d C = rho * second - mass_kg * (*com) * com->transpose();  // central second moment
  *inertia = C.trace() * Eigen::Matrix3d::Identity() - C;
}

ObjectModel make_object(ObjectFamily family, std::mt19937& rng) {
  ObjectModel o;
  o.family = family;
  // Both tessellations consume the same random draws, so they describe the same shape.
  std::mt19937 rng_copy = rng;
  const std::vector<TriangleMesh> fine = make_parts(family, rng, kRenderDetail);
  o.parts = make_parts(family, rng_copy, kContactDetail);
  double volume = 0.0;
  for (const auto& p : fine) {
    volume += p.signed_volume_m3();
    o.render_mesh.append(p);
  }
  // Plastic, wood and ceramic-like densities; thin-walled shapes come out light, as they should.
  const double density = uniform(rng, 350.0, 900.0);
  o.mass_kg = std::clamp(density * volume, 0.02, 0.4);
  o.friction = uniform(rng, 0.5, 1.0);
  compute_mass_properties(fine, o.mass_kg, &o.com_m, &o.inertia_com_kgm2);
  const auto [lo, hi] = o.render_mesh.bounds();
  o.bounds_centre_m = 0.5 * (lo + hi);
  for (const auto& v : o.render_mesh.vertices) {
    o.bounding_radius_m = std::max(o.bounding_radius_m, (v - o.bounds_centre_m).norm());
    o.footprint_radius_m = std::max(o.footprint_radius_m, v.head<2>().norm());
  }
  return o;
}

}  // namespace agdds::arm_sim
