#include "agdds/msg_convert/map_convert.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace agdds::msg_convert {
namespace {

std::string check_array(const char* name, const std::vector<float>& v, size_t expected) {
  std::ostringstream s;
  if (v.size() != expected) {
    s << name << " has " << v.size() << " values, expected " << expected;
    return s.str();
  }
  for (size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      s << name << "[" << i << "] = " << v[i] << " is not finite";
      return s.str();
    }
  }
  return "";
}

template <typename Block>
void copy_to(const std::vector<float>& from, Block&& to) {
  for (Eigen::Index i = 0; i < to.size(); ++i) to.data()[i] = from[static_cast<size_t>(i)];
}

}  // namespace

std::string validate_gaussian_map(const msg::GaussianMap& m) {
  const size_t n = m.num_gaussians();
  for (auto [name, v, k] : {std::tuple{"means", &m.means(), 3}, std::tuple{"log_scales", &m.log_scales(), 1},
                            std::tuple{"opacity_logits", &m.opacity_logits(), 1},
                            std::tuple{"colors", &m.colors(), 3}, std::tuple{"target_logits", &m.target_logits(), 1}}) {
    if (std::string why = check_array(name, *v, k * n); !why.empty()) return why;
  }
  return "";
}

splat::GaussianMap to_splat_map(const msg::GaussianMap& m) {
  if (std::string why = validate_gaussian_map(m); !why.empty()) throw std::invalid_argument("GaussianMap: " + why);
  splat::GaussianMap map;
  map.resize(static_cast<int>(m.num_gaussians()));
  // Row-major N x 3 matrices: data() is x0 y0 z0 x1 ..., the message layout.
  copy_to(m.means(), map.means);
  copy_to(m.log_scales(), map.log_scales);
  copy_to(m.opacity_logits(), map.opacity_logits);
  copy_to(m.colors(), map.colors);
  copy_to(m.target_logits(), map.target_logits);
  return map;
}

void fill_map_arrays(const splat::GaussianMap& map, msg::GaussianMap& out) {
  auto assign = [](const auto& block, std::vector<float>& v) { v.assign(block.data(), block.data() + block.size()); };
  out.num_gaussians(static_cast<uint32_t>(map.size()));
  assign(map.means, out.means());
  assign(map.log_scales, out.log_scales());
  assign(map.opacity_logits, out.opacity_logits());
  assign(map.colors, out.colors());
  assign(map.target_logits, out.target_logits());
}

}  // namespace agdds::msg_convert
