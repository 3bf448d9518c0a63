#pragma once
// Annealed Langevin on the grasp model's success energy E_S: run_langevin with the model as the
// energy (one GraspEnergyWorkspace per pool thread). Grasps are centre_T_tcp (add
// ScenePoints::centre_world to get world_T_tcp).

#include "agdds/inference/grasp_energy_model.hpp"
#include "agdds/inference/langevin.hpp"

namespace agdds::inference {

/// Samples settings.sample_count grasps from exp(-E_S) with the schedule of `settings`
/// (settings.initial_centre_m is in the centre frame: 0 = the target centre).
/// Preconditions: as run_langevin; `index` = model.make_index(points).
LangevinResult sample_grasps(const GraspEnergyModel& model, const ScenePointIndex& index, const LangevinSettings& settings,
                             splat::ThreadPool& pool);

}  // namespace agdds::inference
