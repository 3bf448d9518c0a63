#pragma once
// The pictures of an episode report, written into its folder as the episode goes:
//   views/view_NN_{rgb,depth,target}.png and views.png   each captured view
//   map_vK.png             map version K rendered at every captured camera next to the image
//   candidates_stepS.png   the candidate views of active step S seen from above the target, each a
//                          dot coloured by its score (grey: unreachable), the chosen one ringed,
//                          the views taken before as blue squares
//   grasps.png             the best execution grasps drawn at the last view, coloured by p_S
//   executed.png           the grasp the arm executed, with its outcome
// A picture that cannot be drawn is skipped with a warning: pictures never end an episode.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agdds/image_io/image_io.hpp"
#include "episode_services.hpp"

namespace agdds::orchestrator {

class EpisodePictures {
 public:
  /// Empty `out_dir`: nothing is drawn.
  explicit EpisodePictures(std::string out_dir);

  void add_view(const msg::RgbdFrame& frame);
  /// Writes map_v<version>.png; returns the PSNR (dB) of the map at each captured view.
  nlohmann::json add_map(const msg::GaussianMap& map, const std::vector<CapturedView>& views);
  void add_candidates(int step, const msg::GaussianMap& map, const Eigen::Vector3d& target,
                      const msg::ViewSelectReply& reply, const std::vector<CapturedView>& views_taken);
  void add_grasps(const msg::GraspSet& grasps, const msg::GaussianMap& map, const msg::RgbdFrame& at_view);
  void add_executed(const msg::GraspOutcome& outcome, const msg::GaussianMap& map, const msg::RgbdFrame& at_view);
  /// Writes views.png (every captured view in a row).
  void finish();

 private:
  std::string path(const std::string& name) const;
  void draw_grasps_at(const std::string& name, const msg::GaussianMap& map, const msg::RgbdFrame& at_view,
                      const std::vector<msg::Grasp>& grasps, const std::string& caption);
  std::string out_dir_;
  std::vector<image_io::RgbImage> view_rows_;
};

}  // namespace agdds::orchestrator
