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

TEST(EpisodeTracker, RemembersThePastEpisodesUpToItsLimit) {
  EpisodeTracker t;
  EXPECT_FALSE(t.is_past("ep0"));
  ASSERT_TRUE(t.update(scene("ep0", "o", 1)));
  EXPECT_FALSE(t.is_past("ep0")) << "current, not past";
  ASSERT_TRUE(t.update(scene("ep1", "o", 2)));
  EXPECT_TRUE(t.is_past("ep0"));
  EXPECT_FALSE(t.is_past("ep1"));
  EXPECT_FALSE(t.is_past("ep2")) << "not announced yet";
  ASSERT_TRUE(t.update(scene("ep0", "o", 3)));  // an id opened again is current again
  EXPECT_FALSE(t.is_past("ep0"));
  EXPECT_TRUE(t.is_past("ep1"));
  for (std::uint64_t i = 0; i < EpisodeTracker::kPastEpisodes; ++i)
    ASSERT_TRUE(t.update(scene("later" + std::to_string(i), "o", 10 + i)));
  EXPECT_FALSE(t.is_past("ep1")) << "older than the last kPastEpisodes";
  EXPECT_TRUE(t.is_past("later0"));
  EXPECT_TRUE(t.is_past("ep0"));
}

}  // namespace
}  // namespace agdds::dds
