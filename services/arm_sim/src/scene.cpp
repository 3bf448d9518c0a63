#include "agdds/arm_sim/scene.hpp"

#include <cstring>
#include <stdexcept>

namespace agdds::arm_sim {

const SceneObject& Scene::object(int id) const {
  for (const auto& o : objects)
    if (o.id == id) return o;
  throw std::out_of_range("scene has no object with id " + std::to_string(id));
}

std::uint64_t Scene::pose_hash() const {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](const void* data, size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < n; ++i) {
      h ^= p[i];
      h *= 1099511628211ull;
    }
  };
  mix(&target_id, sizeof target_id);
  for (const auto& o : objects) {
    const int family = static_cast<int>(o.model.family);
    mix(&o.id, sizeof o.id);
    mix(&family, sizeof family);
    mix(o.world_T_object.matrix().data(), 16 * sizeof(double));
  }
  return h;
}

}  // namespace agdds::arm_sim
