#pragma once
// The loss curves of a training run as a PNG: three panels over the epochs, the score-matching
// loss, the AP loss and the validation figures (AP of p_S, AP of p_F, ECE of p_S).

#include <string>
#include <vector>

#include "grasp_training.hpp"

namespace agdds::grasp_training {

/// Writes the curves of `history` to `path` (title on top). Throws std::runtime_error when the
/// file cannot be written. An empty history gives empty panels.
void write_loss_curves_png(const std::string& path, const std::vector<EpochRecord>& history, const std::string& title);

}  // namespace agdds::grasp_training
