#pragma once
// Seeded scene generation: "pile" (objects dropped into a box on the table, settled in Simbody,
// box removed, settled again) and "packed" (objects standing upright side by side). The same
// seed and options give bit-identical poses; settled scenes can be kept on disk (cache_dir).

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

#include "agdds/arm_sim/scene.hpp"

namespace agdds::arm_sim {

struct SceneOptions {
  int object_count = 10;            ///< objects requested; >= 1
  double region_size_m = 0.24;      ///< side of the square drop box / placement area
  double settle_with_box_s = 0.8;   ///< simulated-time caps of the two pile settling phases
  double settle_without_box_s = 0.5;
  /// Objects that end farther than this from the workspace centre (rolled away) are removed.
  double keep_radius_m = 0.3;
  /// Polled after every 0.05 s of simulated settling: true stops the generation by throwing
  /// SceneCancelled (a service that is stopping does not finish a pile first).
  std::function<bool()> cancelled;
  /// Folder of settled scenes (default_scene_cache_dir() for the usual one); empty: settle every
  /// time. A scene found there is the one settling would give, bit for bit: its key covers the
  /// seed, these options, every object's shape and drop pose and the settling code's version.
  std::string cache_dir;
};

struct SceneCancelled : std::runtime_error {
  SceneCancelled() : std::runtime_error("scene generation cancelled") {}
};

/// What settling took; filled by the generators when asked.
struct SettleReport {
  double simulated_s = 0.0;
  double cpu_s = 0.0;
  int removed_objects = 0;
  bool from_cache = false;    ///< the settled poses came from options.cache_dir
  std::string cache_problem;  ///< why the cache could not be read or written; empty when it could
};

/// The settled-scene folder tools and services use by default: $AGDDS_SCENE_CACHE ("off" or empty:
/// none), else $XDG_CACHE_HOME/agdds/scenes, else $HOME/.cache/agdds/scenes; "" when none applies.
std::string default_scene_cache_dir();

/// Pile scene. Precondition: options.object_count >= 1. Throws std::invalid_argument otherwise.
Scene generate_pile_scene(std::uint64_t seed, const SceneOptions& options = {}, SettleReport* report = nullptr);
/// Packed scene: upright objects without overlap (as many as fit, up to object_count).
Scene generate_packed_scene(std::uint64_t seed, const SceneOptions& options = {}, SettleReport* report = nullptr);

}  // namespace agdds::arm_sim
