#include "agdds/inference/grasp_sampling.hpp"

#include "agdds/splat/thread_pool.hpp"

namespace agdds::inference {

LangevinResult sample_grasps(const GraspEnergyModel& model, const ScenePointIndex& index, const LangevinSettings& settings,
                             splat::ThreadPool& pool) {
  std::vector<GraspEnergyWorkspace> workspaces(pool.thread_count(), GraspEnergyWorkspace(model.architecture()));
  const LangevinEnergy energy = [&](const Pose& g, double sigma, Vector6d* gradient_m, int thread) {
    const GraspEvaluation e = evaluate_grasp(model, index, g, sigma, gradient_m != nullptr, workspaces[thread]);
    if (gradient_m) *gradient_m = e.d_energy_success_d_pose;
    return e.head.energy_success;
  };
  return run_langevin(settings, energy, pool);
}

}  // namespace agdds::inference
