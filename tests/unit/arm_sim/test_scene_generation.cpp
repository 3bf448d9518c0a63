#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>

#include "agdds/arm_sim/scene_generation.hpp"

namespace agdds::arm_sim {
namespace {

double lowest_z(const SceneObject& o) {
  double z = 1e9;
  for (const auto& v : o.model.render_mesh.vertices) z = std::min(z, (o.world_T_object * v).z());
  return z;
}

// Full piles take seconds of CPU to settle: the determinism check uses small piles.
TEST(SceneGeneration, GivenTheSameSeedThenPilePosesAreIdenticalAndADifferentSeedDiffers) {
  SceneOptions small;
  small.object_count = 4;
  const Scene a = generate_pile_scene(7, small), b = generate_pile_scene(7, small), c = generate_pile_scene(8, small);
  EXPECT_EQ(a.pose_hash(), b.pose_hash());
  EXPECT_NE(a.pose_hash(), c.pose_hash());
}

TEST(SceneGeneration, GivenAPileThenObjectsRestOnTheTableNearTheWorkspaceWithATarget) {
  SettleReport rep;
  const Scene s = generate_pile_scene(11, {}, &rep);
  std::printf("pile seed 11: %zu objects, simulated %.2f s, cpu %.2f s, removed %d\n", s.objects.size(), rep.simulated_s,
              rep.cpu_s, rep.removed_objects);
  // No bound on cpu_s here: settling speed is a benchmark figure (arm_sim_bench, docs/arm_sim.md),
  // and a timed unit test fails on a loaded machine (20.6 s beside other tests once).
  EXPECT_GE(s.objects.size(), 7u);
  EXPECT_NO_THROW(s.object(s.target_id));
  int touching_table = 0;
  for (const auto& o : s.objects) {
    const double z = lowest_z(o);
    // The fine render mesh may dip a few mm below the coarse contact mesh's resting points, and the
    // elastic foundation gives way a little under the heaviest objects.
    EXPECT_GT(z, -0.006) << "object " << o.id << " sank into the table";
    touching_table += z < 0.003;
    const Eigen::Vector3d c = o.world_T_object * o.model.bounds_centre_m;
    EXPECT_LT((c.head<2>() - s.workspace_centre_m.head<2>()).norm(), 0.3);
    EXPECT_LT(c.z(), 0.15) << "object " << o.id << " did not fall";
  }
  EXPECT_GE(touching_table, 3);
}

TEST(SceneGeneration, GivenAPackedSceneThenObjectsStandUprightWithoutOverlap) {
  SettleReport rep;
  const Scene s = generate_packed_scene(5, {}, &rep);
  std::printf("packed seed 5: %zu objects, cpu %.2f s\n", s.objects.size(), rep.cpu_s);
  EXPECT_GE(s.objects.size(), 5u);
  for (const auto& o : s.objects) {
    EXPECT_GT(o.world_T_object.linear().col(2).z(), 0.95) << "object " << o.id << " tipped over";
    EXPECT_NEAR(lowest_z(o), 0.0, 0.004);
  }
  EXPECT_EQ(generate_packed_scene(5).pose_hash(), s.pose_hash());
}

std::string temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("agdds-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  return dir.string();
}

std::vector<std::filesystem::path> files_in(const std::string& dir) {
  std::vector<std::filesystem::path> out;
  if (std::filesystem::exists(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir)) out.push_back(e.path());
  return out;
}

TEST(SceneGeneration, GivenACacheFolderThenASecondGenerationReadsTheSameSettledPosesWithoutSettling) {
  SceneOptions o;
  o.object_count = 4;
  o.cache_dir = temp_dir("scene-cache");
  SettleReport first, second, plain;
  const Scene a = generate_pile_scene(7, o, &first);
  EXPECT_FALSE(first.from_cache);
  EXPECT_TRUE(first.cache_problem.empty()) << first.cache_problem;
  ASSERT_EQ(files_in(o.cache_dir).size(), 1u);
  const Scene b = generate_pile_scene(7, o, &second);
  EXPECT_TRUE(second.from_cache);
  EXPECT_EQ(b.pose_hash(), a.pose_hash());
  EXPECT_EQ(b.target_id, a.target_id);
  EXPECT_EQ(second.simulated_s, first.simulated_s);
  EXPECT_EQ(second.removed_objects, first.removed_objects);
  std::printf("4-object pile: settled in %.3f s CPU, from the cache in %.3f s\n", first.cpu_s, second.cpu_s);
  EXPECT_LT(second.cpu_s, 0.5 * first.cpu_s);
  // The same as without any cache, bit for bit.
  SceneOptions no_cache = o;
  no_cache.cache_dir.clear();
  EXPECT_EQ(generate_pile_scene(7, no_cache, &plain).pose_hash(), a.pose_hash());
  EXPECT_FALSE(plain.from_cache);

  // Other options or another kind are other entries.
  SceneOptions wider = o;
  wider.region_size_m = 0.3;
  SettleReport other;
  (void)generate_pile_scene(7, wider, &other);
  EXPECT_FALSE(other.from_cache);
  (void)generate_packed_scene(7, o, &other);
  EXPECT_FALSE(other.from_cache);
  EXPECT_EQ(files_in(o.cache_dir).size(), 3u);
  std::filesystem::remove_all(o.cache_dir);
}

TEST(SceneGeneration, GivenADamagedOrUnwritableCacheThenTheSceneIsSettledAndTheProblemSaid) {
  SceneOptions o;
  o.object_count = 3;
  o.cache_dir = temp_dir("scene-cache-bad");
  SettleReport rep;
  const Scene good = generate_packed_scene(5, o, &rep);
  const auto entries = files_in(o.cache_dir);
  ASSERT_EQ(entries.size(), 1u);
  const std::string path = entries[0].string();
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();

  // A moved object (its pose no longer matches the entry's pose hash), then a cut-off file.
  const auto at = text.find("\"pose\":[");
  ASSERT_NE(at, std::string::npos) << text;
  std::string moved = text;
  moved.insert(at + 9, "0.5");
  moved.erase(at + 12, moved.find(',', at + 12) - (at + 12));
  for (const std::string& damaged : {moved, text.substr(0, text.size() / 2)}) {
    std::ofstream(path) << damaged;
    SettleReport r;
    const Scene again = generate_packed_scene(5, o, &r);
    EXPECT_FALSE(r.from_cache);
    EXPECT_NE(r.cache_problem.find("ignored " + path), std::string::npos) << r.cache_problem;
    EXPECT_EQ(again.pose_hash(), good.pose_hash());
    SettleReport fixed;
    (void)generate_packed_scene(5, o, &fixed);
    EXPECT_TRUE(fixed.from_cache) << "the damaged entry was rewritten: " << fixed.cache_problem;
  }

  // A cache "folder" that is a file: settled as usual, the problem said.
  std::filesystem::remove_all(o.cache_dir);
  std::ofstream(o.cache_dir) << "not a folder";
  SettleReport r;
  EXPECT_EQ(generate_packed_scene(5, o, &r).pose_hash(), good.pose_hash());
  EXPECT_NE(r.cache_problem.find("cannot write"), std::string::npos) << r.cache_problem;
  std::filesystem::remove(o.cache_dir);
}

TEST(SceneGeneration, TheDefaultCacheFolderFollowsTheEnvironment) {
  std::map<std::string, std::optional<std::string>> saved;
  for (const char* name : {"AGDDS_SCENE_CACHE", "XDG_CACHE_HOME", "HOME"})
    saved[name] = std::getenv(name) ? std::optional<std::string>(std::getenv(name)) : std::nullopt;
  ::setenv("AGDDS_SCENE_CACHE", "off", 1);
  EXPECT_EQ(default_scene_cache_dir(), "");
  ::setenv("AGDDS_SCENE_CACHE", "/tmp/somewhere", 1);
  EXPECT_EQ(default_scene_cache_dir(), "/tmp/somewhere");
  ::unsetenv("AGDDS_SCENE_CACHE");
  ::setenv("XDG_CACHE_HOME", "/tmp/xdg", 1);
  EXPECT_EQ(default_scene_cache_dir(), "/tmp/xdg/agdds/scenes");
  ::unsetenv("XDG_CACHE_HOME");
  ::setenv("HOME", "/tmp/home", 1);
  EXPECT_EQ(default_scene_cache_dir(), "/tmp/home/.cache/agdds/scenes");
  for (const auto& [name, value] : saved)
    if (value)
      ::setenv(name.c_str(), value->c_str(), 1);
    else
      ::unsetenv(name.c_str());
}

TEST(SceneGeneration, GivenNoObjectsThenItThrows) {
  SceneOptions o;
  o.object_count = 0;
  EXPECT_THROW(generate_pile_scene(1, o), std::invalid_argument);
}

}  // namespace
}  // namespace agdds::arm_sim
