#include <gtest/gtest.h>

#include "episode_runner.hpp"

namespace agdds::orchestrator {
namespace {

msg::Grasp grasp(double p_success, double width_m) {
  msg::Grasp g;
  g.p_success(p_success);
  g.width_m(width_m);
  return g;
}

std::vector<double> p_of(const std::vector<msg::Grasp>& gs) {
  std::vector<double> p;
  for (const auto& g : gs) p.push_back(g.p_success());
  return p;
}

// Best p_S first, as inference sorts them; widths 0 where no target point lies between the fingers.
const std::vector<msg::Grasp> kSet = {grasp(0.99, 0.0), grasp(0.98, 0.041), grasp(0.97, 0.002),
                                      grasp(0.96, 0.030), grasp(0.95, 0.0),   grasp(0.94, 0.050)};

TEST(GraspsToExecute, WithoutAMinimumWidthTheBestTopAreSentInOrder) {
  int narrow = -1;
  EXPECT_EQ(p_of(grasps_to_execute(kSet, 3, 0.0, &narrow)), (std::vector<double>{0.99, 0.98, 0.97}));
  EXPECT_EQ(narrow, 0);
  EXPECT_EQ(grasps_to_execute(kSet, 100, 0.0, &narrow).size(), kSet.size());
}

TEST(GraspsToExecute, NarrowGraspsArePassedOverAndCountedAndTheTopIsFilledFromBelow) {
  int narrow = -1;
  EXPECT_EQ(p_of(grasps_to_execute(kSet, 3, 0.003, &narrow)), (std::vector<double>{0.98, 0.96, 0.94}));
  EXPECT_EQ(narrow, 3);
  // Counting stops with the top: the narrow ones below the last sent are not looked at.
  EXPECT_EQ(p_of(grasps_to_execute(kSet, 1, 0.003, &narrow)), (std::vector<double>{0.98}));
  EXPECT_EQ(narrow, 1);
}

TEST(GraspsToExecute, WhenEveryGraspIsTooNarrowNoneIsSent) {
  int narrow = -1;
  EXPECT_TRUE(grasps_to_execute(kSet, 10, 0.1, &narrow).empty());
  EXPECT_EQ(narrow, 6);
  EXPECT_TRUE(grasps_to_execute({}, 10, 0.0, &narrow).empty());
  EXPECT_EQ(narrow, 0);
}

}  // namespace
}  // namespace agdds::orchestrator
