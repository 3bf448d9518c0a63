// EpisodeTracker: which samples of the episode topic open a new episode.
#include <gtest/gtest.h>

#include "agdds/dds/episode_tracker.hpp"

namespace agdds::dds {
namespace {

msg::SceneDescription scene(const std::string& episode, const std::string& client, std::uint64_t request,
                            msg::ReplyStatus status = msg::STATUS_OK) {
  msg::SceneDescription s;
  s.episode_id(episode);
  s.reply().client_id(client);
  s.reply().request_id(request);
  s.reply().status(status);
  return s;
}

TEST(EpisodeTracker, EachResetOpensOneEpisodeAndRepeatedSamplesDoNot) {
  EpisodeTracker t;
  EXPECT_EQ(t.episode_id(), "");
  EXPECT_EQ(t.generation(), 0u);
  EXPECT_FALSE(t.scene().has_value());

  EXPECT_TRUE(t.update(scene("ep1", "orchestrator-1", 1)));
  EXPECT_EQ(t.episode_id(), "ep1");
  EXPECT_FALSE(t.update(scene("ep1", "orchestrator-1", 1)));  // the same sample again (late joiner, rematch)
  EXPECT_EQ(t.generation(), 1u);

  EXPECT_TRUE(t.update(scene("ep1", "orchestrator-1", 2)));  // the same episode id reset again: a new scene
  EXPECT_EQ(t.generation(), 2u);
  EXPECT_TRUE(t.update(scene("ep2", "orchestrator-1", 3)));
  EXPECT_EQ(t.episode_id(), "ep2");

  EXPECT_FALSE(t.update(scene("ep3", "orchestrator-1", 4, msg::STATUS_INVALID_ARGUMENT)));  // no scene was made
  EXPECT_FALSE(t.update(scene("", "orchestrator-1", 5)));
  EXPECT_EQ(t.episode_id(), "ep2");
  EXPECT_EQ(t.generation(), 3u);
}

}  // namespace
}  // namespace agdds::dds
