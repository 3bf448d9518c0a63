// MapVersionStore: a map version and its Fisher diagonal joined by (episode, version), whatever
// order they arrive in; the newest accepted version wins; old versions are dropped.
#include <gtest/gtest.h>

#include <algorithm>
#include <future>
#include <thread>

#include "agdds/msg_convert/map_versions.hpp"

namespace agdds::msg_convert {
namespace {

msg::GaussianMap map(const std::string& episode, std::uint64_t version, std::vector<std::uint32_t> views) {
  msg::GaussianMap m;
  m.episode_id(episode);
  m.map_version(version);
  m.view_ids(views);
  return m;
}
msg::FisherDiagonal fisher(const std::string& episode, std::uint64_t version) {
  msg::FisherDiagonal f;
  f.episode_id(episode);
  f.map_version(version);
  return f;
}

TEST(MapVersionStore, GivenMapsAndFisherOfTwoEpisodesThenEachEpisodesLatestComesWithItsOwnFisher) {
  MapVersionStore store;
  store.add(fisher("ep1", 1));
  store.add(map("ep1", 1, {0, 1}));
  store.add(map("ep1", 2, {0, 1, 2}));  // its Fisher comes later
  store.add(map("ep2", 1, {0, 1}));
  auto ep1 = store.latest("ep1");
  ASSERT_TRUE(ep1);
  EXPECT_EQ(ep1->map.map_version(), 2u);
  EXPECT_FALSE(ep1->fisher);
  store.add(fisher("ep1", 2));
  EXPECT_EQ(store.latest("ep1")->fisher->map_version(), 2u);
  EXPECT_EQ(store.latest("ep2")->map.map_version(), 1u);
  EXPECT_FALSE(store.latest("ep3"));
  // The newest version that covers view 2.
  auto covers_2 = [](const msg::GaussianMap& m) {
    return std::find(m.view_ids().begin(), m.view_ids().end(), 2u) != m.view_ids().end();
  };
  EXPECT_EQ(store.latest("ep1", covers_2)->map.map_version(), 2u);
  EXPECT_FALSE(store.latest("ep2", covers_2));
}

TEST(MapVersionStore, ForgettingAnEpisodeDropsItsMapsOnlyAndLaterOnesArriveAgain) {
  MapVersionStore store;
  store.add(map("ep", 1, {0, 1}));
  store.add(fisher("ep", 1));
  store.add(map("other", 1, {0, 1}));
  store.forget("ep");  // a new scene under the same id: the old scene's map must not be found
  EXPECT_FALSE(store.latest("ep"));
  EXPECT_TRUE(store.latest("other"));
  store.add(map("ep", 1, {0, 1}));
  ASSERT_TRUE(store.latest("ep"));
  EXPECT_FALSE(store.latest("ep")->fisher) << "the forgotten version's Fisher is gone too";
}

TEST(MapVersionStore, KeepsTheNewestVersionsOnly) {
  MapVersionStore store(2);
  for (std::uint64_t v = 1; v <= 4; ++v) store.add(map("ep", v, {}));
  store.add(fisher("ep", 1));  // a late sample of a dropped version stays dropped
  EXPECT_FALSE(store.latest("ep", [](const msg::GaussianMap& m) { return m.map_version() < 3; }));
  EXPECT_EQ(store.latest("ep")->map.map_version(), 4u);
}

TEST(MapVersionStore, KeepsTheEpisodesThatReceivedSamplesLatest) {
  MapVersionStore store(2, 2);
  store.add(map("a", 1, {}));
  store.add(map("b", 1, {}));
  store.add(fisher("a", 1));  // a is now the fresher of the two
  store.add(map("c", 1, {}));  // drops b
  EXPECT_TRUE(store.latest("a"));
  EXPECT_FALSE(store.latest("b"));
  EXPECT_TRUE(store.latest("c"));
  const auto held = store.held();
  ASSERT_EQ(held.size(), 2u);
  ASSERT_EQ(held.at("a").size(), 1u);
  EXPECT_TRUE(held.at("a")[0].map && held.at("a")[0].fisher);
  EXPECT_FALSE(held.at("c")[0].fisher);
}

TEST(MapVersionStore, WaitsForAMapAndItsFisherFromAnotherThread) {
  MapVersionStore store;
  auto later = std::async(std::launch::async, [&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    store.add(map("ep", 1, {0}));
    store.add(fisher("ep", 1));
  });
  auto m = store.wait_latest("ep", nullptr, std::chrono::milliseconds(5000));
  ASSERT_TRUE(m);
  EXPECT_TRUE(store.wait_fisher("ep", 1, std::chrono::milliseconds(5000)));
  EXPECT_FALSE(store.wait_fisher("ep", 2, std::chrono::milliseconds(10)));
  later.get();
}

TEST(MapVersionStore, FindOrWaitWaitsOnlyForAVersionThatMayStillBeOnItsWay) {
  using std::chrono::milliseconds;
  MapVersionStore store(2);
  store.add(map("ep", 3, {0}));
  store.add(map("ep", 5, {0, 1}));

  const VersionLookup here = store.find_or_wait("ep", 3, milliseconds(5000));
  ASSERT_TRUE(here.found);
  EXPECT_EQ(here.found->map.map_version(), 3u);
  EXPECT_FALSE(here.waited);

  // Version 4 is older than the newest held: it never came or was dropped, so no wait at all.
  const auto t0 = std::chrono::steady_clock::now();
  const VersionLookup older = store.find_or_wait("ep", 4, milliseconds(5000));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, milliseconds(1000));
  EXPECT_FALSE(older.found);
  EXPECT_FALSE(older.waited);
  EXPECT_EQ(older.reason("ep", 4, 5.0, 2), "map version 4 of episode 'ep' is not here (newest: 5; only the newest 2 are kept)");

  // Version 6 may be on its way: it is waited for and found when it arrives from another thread.
  auto later = std::async(std::launch::async, [&] {
    std::this_thread::sleep_for(milliseconds(50));
    store.add(map("ep", 6, {0, 1, 2}));
  });
  const VersionLookup newer = store.find_or_wait("ep", 6, milliseconds(5000));
  later.get();
  ASSERT_TRUE(newer.found);
  EXPECT_EQ(newer.found->map.map_version(), 6u);
  EXPECT_TRUE(newer.waited);
  EXPECT_GT(newer.waited_s, 0.03);
  EXPECT_EQ(newer.reason("ep", 6, 5.0, 2), "");

  // Nothing arrives: the reason says how long it waited, and whether the episode has any map.
  const VersionLookup never = store.find_or_wait("ep", 9, milliseconds(20));
  EXPECT_TRUE(never.waited);
  EXPECT_EQ(never.reason("ep", 9, 0.02, 2), "map version 9 of episode 'ep' is not here within 0.02 s (newest: 6; only the newest 2 are kept)");
  const VersionLookup none = store.find_or_wait("other", 1, milliseconds(20));
  EXPECT_EQ(none.reason("other", 1, 0.02, 2), "no map of episode 'other' received within 0.02 s (is mapping running?)");
}

}  // namespace
}  // namespace agdds::msg_convert
