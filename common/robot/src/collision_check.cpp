#include "agdds/robot/collision_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace agdds::robot {
namespace {

constexpr double kClusterCell = 0.02;  // m: obstacle points are grouped into cells of this size

// Signed distance from p (shape frame) to the primitive: negative inside.
double box_distance(const Eigen::Vector3d& half, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p.cwiseAbs() - half;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

double cylinder_distance(double r, double half_len, const Eigen::Vector3d& p) {
  const double dr = std::hypot(p.x(), p.y()) - r;
  const double dz = std::abs(p.z()) - half_len;
  return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0)) + std::min(std::max(dr, dz), 0.0);
}

struct ShapeData {
  Shape::Kind kind;
  Eigen::Vector3d half;   // box: half extents; cylinder: (r, half length, 0); sphere: (r, 0, 0)
  Pose link_T_shape;
  double bound_radius;    // sphere about the shape origin containing the shape
};

double shape_distance(const ShapeData& s, const Eigen::Vector3d& p) {
  switch (s.kind) {
    case Shape::Kind::kBox: return box_distance(s.half, p);
    case Shape::Kind::kCylinder: return cylinder_distance(s.half[0], s.half[1], p);
    case Shape::Kind::kSphere: break;
  }
  return p.norm() - s.half[0];
}

struct LinkData {
  int link;
  std::vector<ShapeData> shapes;
  bool may_touch_table;
};

struct Cluster {
  Eigen::Vector3d centre;
  double radius;
  int begin, end;  // into ObstacleData::points
};

struct ObstacleData {
  int id;
  Eigen::Vector3d centre;
  double radius;
  std::vector<Eigen::Vector3d> points;  // grouped by cluster
  std::vector<Cluster> clusters;
};

struct Hit {
  double penetration = -std::numeric_limits<double>::infinity();
  int link = -1;
  int obstacle_id = -1;
  double margin = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  bool found() const { return link >= 0; }
  void offer(double pen, int l, int id, double m, const Eigen::Vector3d& p) {
    if (pen > penetration) {
      penetration = pen;
      link = l;
      obstacle_id = id;
      margin = m;
      point = p;
    }
  }
};

std::pair<Eigen::Vector3d, double> bounding_sphere(const std::vector<Eigen::Vector3d>& pts, int begin, int end) {
  Eigen::Vector3d lo = pts[begin], hi = pts[begin];
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(pts[i]);
    hi = hi.cwiseMax(pts[i]);
  }
  const Eigen::Vector3d c = 0.5 * (lo + hi);
  double r2 = 0;
  for (int i = begin; i < end; ++i) r2 = std::max(r2, (pts[i] - c).squaredNorm());
  return {c, std::sqrt(r2)};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Obstacle

Obstacle Obstacle::from_points(int id, std::vector<Eigen::Vector3d> points) {
  for (const auto& p : points)
    if (!p.allFinite()) throw std::invalid_argument("Obstacle::from_points: non-finite point");
  Obstacle o;
  o.id = id;
  o.points = std::move(points);
  if (!o.points.empty()) {
    const auto [c, r] = bounding_sphere(o.points, 0, static_cast<int>(o.points.size()));
    o.centre = c;
    o.radius_m = r;
  }
  return o;
}

Obstacle Obstacle::from_mesh(int id, const TriangleMesh& mesh, const Pose& world_T_mesh, double spacing_m) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) throw std::invalid_argument("Obstacle::from_mesh: spacing must be > 0");
  if (mesh.vertices.empty()) throw std::invalid_argument("Obstacle::from_mesh: empty mesh");
  const int nv = static_cast<int>(mesh.vertices.size());
  for (const auto& t : mesh.triangles)
    if (t.minCoeff() < 0 || t.maxCoeff() >= nv) throw std::invalid_argument("Obstacle::from_mesh: triangle index out of range");

  // Points are deduplicated on a grid far finer than the spacing (shared vertices and edge samples
  // of neighbouring triangles), keeping the order of first appearance.
  const double q = 1e-4 * spacing_m;
  struct KeyHash {
    size_t operator()(const std::array<long long, 3>& k) const {
      size_t h = 1469598103934665603ull;
      for (long long v : k) h = (h ^ static_cast<size_t>(v)) * 1099511628211ull;
      return h;
    }
  };
  std::unordered_map<std::array<long long, 3>, int, KeyHash> seen;
  std::vector<Eigen::Vector3d> pts;
  auto add = [&](const Eigen::Vector3d& p_mesh) {
    const std::array<long long, 3> key{std::llround(p_mesh.x() / q), std::llround(p_mesh.y() / q), std::llround(p_mesh.z() / q)};
    if (seen.emplace(key, 0).second) pts.push_back(world_T_mesh * p_mesh);
  };
  for (const auto& v : mesh.vertices) add(v);
  // A triangle is covered by its vertices within (longest edge) / sqrt(3) (the circumradius of an
  // acute triangle, half the longest edge otherwise); the barycentric grid with n steps per edge
  // splits it into similar triangles with edges L / n.
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = std::max(1, static_cast<int>(std::ceil(longest / (std::sqrt(3.0) * spacing_m) - 1e-9)));
    if (n == 1) continue;  // the vertices suffice
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
        add(a + u * (b - a) + v * (c - a));
      }
    }
  }
  return from_points(id, std::move(pts));
}

// ---------------------------------------------------------------------------------------------
// CollisionReport

std::string CollisionReport::describe() const {
  if (!collides) return "";
  std::ostringstream s;
  s << link << " would come within " << std::setprecision(3) << margin_m << " m of ";
  if (obstacle_id == -1)
    s << "the table";
  else
    s << "object " << obstacle_id;
  s << " (" << std::setprecision(2) << penetration_m << " m too close)";
  if (on_path) s << " at " << static_cast<int>(std::lround(100.0 * path_fraction)) << " % of the path";
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// CollisionChecker

struct CollisionChecker::Impl {
  std::vector<LinkData> links;  // links with collision shapes, in description order
  std::vector<ObstacleData> obstacles;
  bool table = true;

  // Indices into `links` of the named links (all for an empty list), in description order.
  std::vector<int> select(const RobotDescription& d, const std::vector<std::string>& names) const {
    std::vector<int> out;
    if (names.empty()) {
      for (size_t i = 0; i < links.size(); ++i) out.push_back(static_cast<int>(i));
      return out;
    }
    std::vector<bool> want(d.links.size(), false);
    for (const auto& n : names) want[d.link_index(n)] = true;
    for (size_t i = 0; i < links.size(); ++i)
      if (want[links[i].link]) out.push_back(static_cast<int>(i));
    return out;
  }
};

CollisionChecker::CollisionChecker(const RobotModel& model, std::vector<Obstacle> obstacles, CollisionOptions options)
    : model_(&model), obstacles_(std::move(obstacles)), options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  if (!(options_.margin_m >= 0.0) || !std::isfinite(options_.margin_m))
    throw std::invalid_argument("CollisionChecker: margin_m must be finite and >= 0");
  if (!(options_.max_step_rad > 0.0) || !std::isfinite(options_.max_step_rad))
    throw std::invalid_argument("CollisionChecker: max_step_rad must be finite and > 0");
  impl_->table = !std::isnan(options_.table_z_m);
  if (impl_->table && (!std::isfinite(options_.table_z_m) || !std::isfinite(options_.table_margin_m)))
    throw std::invalid_argument("CollisionChecker: table_z_m and table_margin_m must be finite (or table_z_m NaN)");

  const RobotDescription& d = model.description();
  std::vector<bool> on_table(d.links.size(), false);
  if (options_.links_on_table.empty())
    on_table[0] = true;
  else
    for (const auto& n : options_.links_on_table) on_table[d.link_index(n)] = true;

  for (size_t l = 0; l < d.links.size(); ++l) {
    if (d.links[l].collisions.empty()) continue;
    LinkData ld{static_cast<int>(l), {}, on_table[l]};
    for (const Shape& s : d.links[l].collisions) {
      ShapeData sd{s.kind, Eigen::Vector3d::Zero(), s.link_T_shape, 0.0};
      switch (s.kind) {
        case Shape::Kind::kBox:
          sd.half = 0.5 * s.size_m;
          sd.bound_radius = sd.half.norm();
          break;
        case Shape::Kind::kCylinder:
          sd.half = Eigen::Vector3d(s.size_m[0], 0.5 * s.size_m[1], 0.0);
          sd.bound_radius = std::hypot(sd.half[0], sd.half[1]);
          break;
        case Shape::Kind::kSphere:
          sd.half = Eigen::Vector3d(s.size_m[0], 0.0, 0.0);
          sd.bound_radius = s.size_m[0];
          break;
      }
      ld.shapes.push_back(sd);
    }
    impl_->links.push_back(std::move(ld));
  }

  for (const Obstacle& o : obstacles_) {
    if (o.id == -1) throw std::invalid_argument("CollisionChecker: obstacle id -1 is reserved for the table");
    if (!o.centre.allFinite() || !std::isfinite(o.radius_m))
      throw std::invalid_argument("CollisionChecker: obstacle " + std::to_string(o.id) + " has a non-finite bounding sphere");
    for (const auto& p : o.points) {
      if (!p.allFinite()) throw std::invalid_argument("CollisionChecker: obstacle " + std::to_string(o.id) + " has a non-finite point");
      if ((p - o.centre).norm() > o.radius_m * (1 + 1e-9) + 1e-12)
        throw std::invalid_argument("CollisionChecker: obstacle " + std::to_string(o.id) +
                                    " has a point outside its bounding sphere (use Obstacle::from_points)");
    }
    if (o.points.empty()) continue;
    // Clusters: points grouped by a kClusterCell grid (std::map: a deterministic order).
    std::map<std::array<long long, 3>, std::vector<int>> cells;
    for (size_t i = 0; i < o.points.size(); ++i) {
      const Eigen::Vector3d& p = o.points[i];
      cells[{static_cast<long long>(std::floor(p.x() / kClusterCell)), static_cast<long long>(std::floor(p.y() / kClusterCell)),
             static_cast<long long>(std::floor(p.z() / kClusterCell))}]
          .push_back(static_cast<int>(i));
    }
    ObstacleData od{o.id, o.centre, o.radius_m, {}, {}};
    od.points.reserve(o.points.size());
    for (const auto& [key, idx] : cells) {
      const int begin = static_cast<int>(od.points.size());
      for (int i : idx) od.points.push_back(o.points[i]);
      const int end = static_cast<int>(od.points.size());
      const auto [c, r] = bounding_sphere(od.points, begin, end);
      od.clusters.push_back({c, r, begin, end});
    }
    impl_->obstacles.push_back(std::move(od));
  }
}

CollisionChecker::~CollisionChecker() = default;
CollisionChecker::CollisionChecker(CollisionChecker&&) noexcept = default;
CollisionChecker& CollisionChecker::operator=(CollisionChecker&&) noexcept = default;

const std::vector<Obstacle>& CollisionChecker::obstacles() const { return obstacles_; }
const CollisionOptions& CollisionChecker::options() const { return options_; }

namespace {

// Deepest hit of the selected links at q (Hit::found() false when free).
Hit check_configuration(const RobotModel& model, const std::vector<LinkData>& links, const std::vector<int>& selected,
                        const std::vector<ObstacleData>& obstacles, const CollisionOptions& opt, bool table,
                        const Eigen::VectorXd& q) {
  Hit hit;
  const double margin = opt.margin_m;
  const double table_limit = opt.table_z_m + opt.table_margin_m;
  // Link poses of this configuration: one RobotModel::link_pose call per link, except the root
  // (welded at the origin) and links on a fixed joint whose parent's pose is known already.
  const RobotDescription& d = model.description();
  std::vector<Pose> pose(d.links.size());
  std::vector<char> known(d.links.size(), 0);
  pose[0] = Pose::Identity();
  known[0] = 1;
  for (int li : selected) {
    const LinkData& ld = links[li];
    const int pj = d.links[ld.link].parent_joint;
    if (!known[ld.link]) {
      if (pj >= 0 && !d.joints[pj].moves() && known[d.joints[pj].parent_link])
        pose[ld.link] = pose[d.joints[pj].parent_link] * d.joints[pj].parent_T_joint;
      else
        pose[ld.link] = model.link_pose(q, ld.link);
      known[ld.link] = 1;
    }
    const Pose& root_T_link = pose[ld.link];
    for (const ShapeData& s : ld.shapes) {
      const Pose T = root_T_link * s.link_T_shape;
      const Eigen::Matrix3d R = T.linear();
      const Eigen::Vector3d c = T.translation();

      if (table && !ld.may_touch_table) {
        // Lowest point of the shape in the world.
        Eigen::Vector3d low = c;
        switch (s.kind) {
          case Shape::Kind::kBox:
            for (int i = 0; i < 3; ++i) low -= (R(2, i) >= 0 ? 1.0 : -1.0) * s.half[i] * R.col(i);
            break;
          case Shape::Kind::kCylinder: {
            const Eigen::Vector3d a = R.col(2);
            low -= (a.z() >= 0 ? 1.0 : -1.0) * s.half[1] * a;
            // Rim: the direction in the disc plane that points most downwards.
            const Eigen::Vector3d down = Eigen::Vector3d::UnitZ() - a.z() * a;
            if (down.norm() > 1e-12) low -= s.half[0] * down.normalized();
            break;
          }
          case Shape::Kind::kSphere: low.z() -= s.half[0]; break;
        }
        if (low.z() < table_limit) hit.offer(table_limit - low.z(), ld.link, -1, opt.table_margin_m, low);
      }

      // Rejects: the shape's bounding sphere against the obstacle's, then the exact distance of a
      // sphere's centre minus its radius (distances are 1-Lipschitz) for the obstacle and each cluster.
      const double reach = s.bound_radius + margin;
      const Eigen::Matrix3d Rt = R.transpose();
      for (const ObstacleData& o : obstacles) {
        if ((o.centre - c).squaredNorm() >= (reach + o.radius) * (reach + o.radius)) continue;
        if (shape_distance(s, Rt * (o.centre - c)) - o.radius >= margin) continue;
        for (const Cluster& cl : o.clusters) {
          if ((cl.centre - c).squaredNorm() >= (reach + cl.radius) * (reach + cl.radius)) continue;
          if (shape_distance(s, Rt * (cl.centre - c)) - cl.radius >= margin) continue;
          for (int i = cl.begin; i < cl.end; ++i) {
            const double dist = shape_distance(s, Rt * (o.points[i] - c));
            if (dist < margin) hit.offer(margin - dist, ld.link, o.id, margin, o.points[i]);
          }
        }
      }
    }
  }
  return hit;
}

void check_q(const RobotModel& model, const Eigen::VectorXd& q, const char* what) {
  if (q.size() != model.dof())
    throw std::invalid_argument(std::string("CollisionChecker: ") + what + " has " + std::to_string(q.size()) +
                                " entries, the robot has " + std::to_string(model.dof()) + " moving joints");
  if (!q.allFinite()) throw std::invalid_argument(std::string("CollisionChecker: ") + what + " has non-finite entries");
}

}  // namespace

CollisionReport CollisionChecker::check(const Eigen::VectorXd& q, const std::vector<std::string>& links) const {
  return check_path({q}, links);
}

CollisionReport CollisionChecker::check_path(const std::vector<Eigen::VectorXd>& waypoints,
                                             const std::vector<std::string>& links) const {
  if (waypoints.empty()) throw std::invalid_argument("CollisionChecker::check_path: no waypoints");
  for (const auto& w : waypoints) check_q(*model_, w, "a waypoint");
  const std::vector<int> selected = impl_->select(model_->description(), links);

  double total = 0;
  for (size_t i = 0; i + 1 < waypoints.size(); ++i) total += (waypoints[i + 1] - waypoints[i]).norm();

  CollisionReport r;
  r.on_path = waypoints.size() > 1;
  auto test = [&](const Eigen::VectorXd& q, double arc) {
    ++r.configurations_checked;
    const Hit h = check_configuration(*model_, impl_->links, selected, impl_->obstacles, options_, impl_->table, q);
    if (!h.found()) return false;
    r.collides = true;
    r.link = model_->description().links[h.link].name;
    r.obstacle_id = h.obstacle_id;
    r.path_fraction = total > 0 ? std::clamp(arc / total, 0.0, 1.0) : 0.0;
    r.penetration_m = h.penetration;
    r.margin_m = h.margin;
    r.q = q;
    r.point_world = h.point;
    return true;
  };

  if (test(waypoints[0], 0.0)) return r;
  double arc = 0;
  for (size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const Eigen::VectorXd delta = waypoints[i + 1] - waypoints[i];
    const double len = delta.norm();
    if (len == 0.0) continue;  // a repeated waypoint: already checked
    const int steps = std::max(1, static_cast<int>(std::ceil(delta.cwiseAbs().maxCoeff() / options_.max_step_rad - 1e-9)));
    for (int k = 1; k <= steps; ++k) {
      const double t = static_cast<double>(k) / steps;
      const Eigen::VectorXd q = k == steps ? waypoints[i + 1] : Eigen::VectorXd(waypoints[i] + t * delta);
      if (test(q, arc + t * len)) return r;
    }
    arc += len;
  }
  return r;
}

}  // namespace agdds::robot
