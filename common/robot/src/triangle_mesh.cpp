#include "agdds/robot/triangle_mesh.hpp"

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace agdds::robot {

void TriangleMesh::append(const TriangleMesh& other, const Pose& T) {
  const int base = static_cast<int>(vertices.size());
  for (const auto& v : other.vertices) vertices.push_back(T * v);
  for (const auto& t : other.triangles) triangles.emplace_back(t.array() + base);
}

void TriangleMesh::merge_duplicate_vertices(double tol) {
  std::map<std::array<long long, 3>, int> index_of;
  std::vector<int> remap(vertices.size());
  std::vector<Eigen::Vector3d> kept;
  for (size_t i = 0; i < vertices.size(); ++i) {
    const std::array<long long, 3> key{std::llround(vertices[i].x() / tol), std::llround(vertices[i].y() / tol),
                                       std::llround(vertices[i].z() / tol)};
    const auto [it, inserted] = index_of.emplace(key, static_cast<int>(kept.size()));
    if (inserted) kept.push_back(vertices[i]);
    remap[i] = it->second;
  }
  vertices = std::move(kept);
  for (auto& t : triangles) t = Eigen::Vector3i(remap[t[0]], remap[t[1]], remap[t[2]]);
}

double TriangleMesh::signed_volume_m3() const {
  double v6 = 0.0;
  for (const auto& t : triangles) v6 += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  return v6 / 6.0;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> TriangleMesh::bounds() const {
  if (vertices.empty()) throw std::invalid_argument("TriangleMesh::bounds: empty mesh");
  Eigen::Vector3d lo = vertices[0], hi = vertices[0];
  for (const auto& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo, hi};
}

TriangleMesh make_box_mesh(const Eigen::Vector3d& size_m, int divisions) {
  if (!(size_m.minCoeff() > 0.0) || divisions < 1) throw std::invalid_argument("make_box_mesh: size must be > 0 and divisions >= 1");
  TriangleMesh m;
  const Eigen::Vector3d h = 0.5 * size_m;
  const int n = divisions;
  // For each face: outward normal axis a with sign s, and in-face axes (u, w) with u x w = s * e_a.
  for (int a = 0; a < 3; ++a) {
    for (int s : {-1, 1}) {
      int u = (a + 1) % 3, w = (a + 2) % 3;
      if (s < 0) std::swap(u, w);
      const int base = static_cast<int>(m.vertices.size());
      for (int i = 0; i <= n; ++i) {
        for (int j = 0; j <= n; ++j) {
          Eigen::Vector3d p;
          p[a] = s * h[a];
          p[u] = -h[u] + 2.0 * h[u] * i / n;
          p[w] = -h[w] + 2.0 * h[w] * j / n;
          m.vertices.push_back(p);
        }
      }
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          const int v00 = base + i * (n + 1) + j, v10 = v00 + (n + 1), v01 = v00 + 1, v11 = v10 + 1;
          m.triangles.emplace_back(v00, v10, v11);
          m.triangles.emplace_back(v00, v11, v01);
        }
      }
    }
  }
  m.merge_duplicate_vertices(1e-9 * std::max(1.0, size_m.maxCoeff()));
  return m;
}

TriangleMesh make_lathe_mesh(const std::vector<Eigen::Vector2d>& profile, int segments) {
  const int n = static_cast<int>(profile.size());
  if (n < 3 || segments < 3) throw std::invalid_argument("make_lathe_mesh: need >= 3 profile points and >= 3 segments");
  if (profile.front().x() != 0.0 || profile.back().x() != 0.0)
    throw std::invalid_argument("make_lathe_mesh: profile must start and end on the axis (radius 0)");
  for (int i = 1; i + 1 < n; ++i)
    if (!(profile[i].x() > 0.0)) throw std::invalid_argument("make_lathe_mesh: inner profile radii must be > 0");
  TriangleMesh m;
  m.vertices.emplace_back(0.0, 0.0, profile.front().y());  // bottom pole: index 0
  for (int i = 1; i + 1 < n; ++i) {
    for (int k = 0; k < segments; ++k) {
      const double phi = 2.0 * M_PI * k / segments;
      m.vertices.emplace_back(profile[i].x() * std::cos(phi), profile[i].x() * std::sin(phi), profile[i].y());
    }
  }
  const int top = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0.0, 0.0, profile.back().y());
  auto ring = [&](int i, int k) { return 1 + (i - 1) * segments + (k % segments); };
  for (int k = 0; k < segments; ++k) m.triangles.emplace_back(0, ring(1, k + 1), ring(1, k));
  for (int i = 1; i + 2 < n; ++i) {
    for (int k = 0; k < segments; ++k) {
      m.triangles.emplace_back(ring(i, k), ring(i, k + 1), ring(i + 1, k + 1));
      m.triangles.emplace_back(ring(i, k), ring(i + 1, k + 1), ring(i + 1, k));
    }
  }
  for (int k = 0; k < segments; ++k) m.triangles.emplace_back(top, ring(n - 2, k), ring(n - 2, k + 1));
  return m;
}

TriangleMesh make_cylinder_mesh(double r, double len, int segments) {
  if (!(r > 0.0 && len > 0.0)) throw std::invalid_argument("make_cylinder_mesh: radius and length must be > 0");
  const double h = 0.5 * len;
  // Extra rings on the caps keep cap triangles similar in size to the wall ones.
  return make_lathe_mesh({{0, -h}, {0.5 * r, -h}, {r, -h}, {r, 0.0}, {r, h}, {0.5 * r, h}, {0, h}}, segments);
}

TriangleMesh make_ellipsoid_mesh(const Eigen::Vector3d& abc, int segments, int rings) {
  if (!(abc.minCoeff() > 0.0) || rings < 2) throw std::invalid_argument("make_ellipsoid_mesh: semi-axes must be > 0, rings >= 2");
  std::vector<Eigen::Vector2d> prof;
  for (int i = 0; i <= rings; ++i) {
    const double th = M_PI * i / rings;  // from the south pole up
    prof.emplace_back(i == 0 || i == rings ? 0.0 : std::sin(th), -std::cos(th));
  }
  TriangleMesh m = make_lathe_mesh(prof, segments);
  for (auto& v : m.vertices) v = v.cwiseProduct(abc);
  return m;
}

TriangleMesh make_sphere_mesh(double r, int segments, int rings) {
  return make_ellipsoid_mesh(Eigen::Vector3d::Constant(r), segments, rings);
}

TriangleMesh make_capsule_mesh(double r, double len, int segments, int rings) {
  if (!(r > 0.0 && len >= 0.0) || rings < 2) throw std::invalid_argument("make_capsule_mesh: radius > 0, length >= 0, rings >= 2");
  std::vector<Eigen::Vector2d> prof;
  const int half = rings / 2 > 0 ? rings / 2 : 1;
  for (int i = 0; i <= half; ++i) {
    const double th = 0.5 * M_PI * i / half;
    prof.emplace_back(i == 0 ? 0.0 : r * std::sin(th), -0.5 * len - r * std::cos(th));
  }
  for (int i = 0; i <= half; ++i) {
    const double th = 0.5 * M_PI * i / half;
    prof.emplace_back(i == half ? 0.0 : r * std::cos(th), 0.5 * len + r * std::sin(th));
  }
  return make_lathe_mesh(prof, segments);
}

TriangleMesh make_shape_mesh(const Shape& s) {
  switch (s.kind) {
    case Shape::Kind::kBox: {
      // About 1.5 cm quads: fine enough for elastic-foundation contact against small objects.
      const int div = std::max(1, std::min(8, static_cast<int>(std::ceil(s.size_m.maxCoeff() / 0.015))));
      return make_box_mesh(s.size_m, div);
    }
    case Shape::Kind::kCylinder: return make_cylinder_mesh(s.size_m[0], s.size_m[1], 20);
    case Shape::Kind::kSphere: return make_sphere_mesh(s.size_m[0], 16, 8);
  }
  throw std::invalid_argument("make_shape_mesh: unknown shape kind");
}

}  // namespace agdds::robot
