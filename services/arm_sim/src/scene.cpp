#include "agdds/arm_sim/scene.hpp"

#include <cstring>
#include <stdexcept>

#include "fnv1a.hpp"

namespace agdds::arm_sim {

const SceneObject& Scene::object(int id) const {
  for (const auto& o : objects)
    if (o.id == id) return o;
  throw std::out_of_range("scene has no object with id " + std::to_string(id));
}

std::uint64_t Scene::pose_hash() const {
  Fnv1a f;
  f.mix_value(target_id);
  for (const auto& o : objects) {
    f.mix_value(o.id);
    f.mix_value(static_cast<int>(o.model.family));
    f.mix(o.world_T_object.matrix().data(), 16 * sizeof(double));
  }
  return f.h;
}

}  // namespace agdds::arm_sim
