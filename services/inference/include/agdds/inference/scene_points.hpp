#pragma once
// What the grasp model is conditioned on (docs/method.md, grasp model): points taken from the
// Gaussian means of the map. Filled by the map -> points extraction; gradients of the model with
// respect to these columns flow back to the selected Gaussians' means.

#include <Eigen/Core>

namespace agdds::inference {
/// What the grasp model sees of the map: Gaussian means near the target, relative to centre_world (metres).
struct ScenePoints {
  Eigen::Vector3d centre_world = Eigen::Vector3d::Zero();  ///< target centre in the world
  Eigen::Matrix3Xd target;      ///< target points relative to centre_world, one per column (<= 512)
  Eigen::Matrix3Xd background;  ///< background points near the target, same frame (<= 512)
};
}
