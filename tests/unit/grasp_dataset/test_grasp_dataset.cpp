// The grasp dataset: its shard format (zstd-framed JSON records, compact map points) and
// agdds_grasp_dataset as a process (what one scene record holds, resuming after a killed run,
// merging a range made in parts).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "grasp_dataset_io.hpp"

namespace agdds::grasp_dataset {
namespace {

using nlohmann::json;

class GraspDataset : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() / ("agdds_grasp_dataset_" + std::to_string(static_cast<long>(::getpid())) +
                                                    "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::filesystem::path dir;
};

TEST(MapPoints, GivenAMapThenOnlyOpaqueGaussiansNearTheOriginAreKeptToATenthOfAMillimetre) {
  splat::GaussianMap map;
  map.set_zero(4);
  map.means << 0.51f, 0.0f, 0.02f,   //
      0.5f, 0.1f, 0.0f,              // opaque but 0.1 m away: kept with radius 0.15
      0.5f, 0.3f, 0.0f,              // too far
      0.49f, -0.01f, 0.03f;          // transparent
  map.opacity_logits << 3.0f, 0.0f, 3.0f, -3.0f;
  map.target_logits << 4.0f, -4.0f, 0.0f, 0.0f;
  const MapPoints p = select_map_points(map, {0.5, 0.0, 0.0}, 0.15);
  ASSERT_EQ(p.offsets_m.cols(), 2);
  const MapPoints back = decode_map_points(json::parse(encode_map_points(p).dump()));
  ASSERT_EQ(back.offsets_m.cols(), 2);
  EXPECT_LT((back.offsets_m - p.offsets_m).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-7);
  EXPECT_NEAR(back.offsets_m(0, 0), 0.01, 1e-4);
  EXPECT_NEAR(back.target_prob[0], 1.0 / (1.0 + std::exp(-4.0)), 1.0 / 255);
  EXPECT_NEAR(back.opacity[1], 0.5, 1.0 / 255);
  json bad = encode_map_points(p);
  bad["count"] = 3;
  EXPECT_THROW(decode_map_points(bad), std::runtime_error);
}

TEST_F(GraspDataset, GivenATruncatedLastRecordThenReadingDropsItAndRepairCutsTheFile) {
  const std::string path = (dir / "s.zst").string();
  append_record(path, {{"type", "header"}});
  append_record(path, {{"seed", 1}});
  const auto whole = std::filesystem::file_size(path);
  append_record(path, {{"seed", 2}, {"padding", std::string(500, 'x')}});
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 5);
  EXPECT_EQ(read_shard(path).size(), 2u);
  EXPECT_GT(std::filesystem::file_size(path), whole) << "without repair the file stays as it is";
  EXPECT_EQ(read_shard(path, true).size(), 2u);
  EXPECT_EQ(std::filesystem::file_size(path), whole);
  append_record(path, {{"seed", 3}});
  const auto records = read_shard(path);
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[2]["seed"], 3);
}

int run_tool(const std::string& args) {
  const std::string cmd = std::string(AGDDS_BIN_GRASP_DATASET) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Everything but the timings, which depend on the machine.
json without_timings(json j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& k = it.key();
      if (k.size() > 2 && k.compare(k.size() - 2, 2, "_s") == 0 && k != "motion_time_s") it = j.erase(it);
      else *it = without_timings(*it), ++it;
    }
  } else if (j.is_array()) {
    for (auto& v : j) v = without_timings(v);
  }
  return j;
}

TEST_F(GraspDataset, GivenOneSceneThenItsRecordHasFiveViewsFourMapsAndLabelledGrasps) {
  const std::string path = (dir / "one.zst").string();
  ASSERT_EQ(run_tool("--quick --seeds 3:4 --out " + path), 0);
  const auto records = read_shard(path);
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0]["type"], "header");
  const json& scene = records[1];
  ASSERT_FALSE(scene.contains("error")) << scene["error"];
  EXPECT_EQ(scene["seed"], 3);
  ASSERT_EQ(scene["views"].size(), 5u);
  EXPECT_TRUE(scene["views"][0]["fixed"].get<bool>());
  EXPECT_FALSE(scene["views"][4]["fixed"].get<bool>());
  ASSERT_EQ(scene["maps"].size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(scene["maps"][k]["views"], k + 2);
    const MapPoints p = decode_map_points(scene["maps"][k]["points"]);
    EXPECT_GT(p.offsets_m.cols(), 100) << "map " << k;
    EXPECT_LE(p.offsets_m.colwise().norm().maxCoeff(), 0.15f + 1e-4f);
    EXPECT_GT(scene["maps"][k]["stored_target"].get<int>(), 10) << "the target is in the map";
  }
  const json& grasps = scene["grasps"];
  std::map<std::string, int> clear, blocked;
  for (const json& g : grasps) {
    EXPECT_TRUE(g["outcome"] == "success" || g["outcome"] == "drop" || g["outcome"] == "fail") << g;
    (g["by"] == "physics" ? clear : blocked)[g["source"]]++;
    if (g["by"] == "precheck") {
      EXPECT_EQ(g["outcome"], "fail") << "a pre-check refusal is a failure";
      EXPECT_FALSE(g["arm_executable"].get<bool>());
    }
    if (g["arm_executable"].get<bool>()) EXPECT_EQ(g["arm_reason"], "");
    else EXPECT_NE(g["arm_reason"], "");
  }
  // --quick quotas: up to 4 clear + 2 blocked antipodal and perturbed grasps, 4 random ones.
  EXPECT_EQ(clear["antipodal"], 4) << "a packed scene has clear antipodal grasps of its target";
  EXPECT_LE(blocked["antipodal"], 2);
  EXPECT_LE(clear["perturbed"], 4);
  EXPECT_LE(blocked["perturbed"], 2);
  EXPECT_EQ(clear["random"] + blocked["random"], 4);
  EXPECT_EQ(grasps[0]["source"], "antipodal");
  EXPECT_EQ(grasps[grasps.size() - 1]["source"], "random");
}

TEST_F(GraspDataset, GivenAKilledRunThenResumingGivesTheSameRecordsAsOneRun) {
  const std::string whole = (dir / "whole.zst").string(), parts = (dir / "parts.zst").string();
  // Seed 11 is a single object (agdds_grasp_dataset --list): quick to settle.
  const std::string args = "--quick --antipodal 2 --perturbed 1 --random 1 --steps-per-view 10 --seeds 11:12";
  ASSERT_EQ(run_tool(args + " --out " + whole), 0);
  ASSERT_EQ(run_tool(args + " --out " + parts), 0);
  // Killed while writing the scene record: half of it is on disk.
  std::filesystem::resize_file(parts, std::filesystem::file_size(parts) - 40);
  ASSERT_EQ(read_shard(parts).size(), 1u);
  ASSERT_EQ(run_tool(args + " --out " + parts), 0);
  const auto a = read_shard(whole), b = read_shard(parts);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(without_timings(a[i]), without_timings(b[i])) << "record " << i;
  EXPECT_EQ(run_tool(args + " --out " + parts), 0) << "a complete shard: nothing to do";
  EXPECT_EQ(read_shard(parts).size(), 2u);
  EXPECT_NE(run_tool("--quick --antipodal 3 --seeds 11:12 --out " + parts), 0) << "other settings: refused";
  // No settings given: the shard goes on with its own (the defaults are not those of --quick).
  EXPECT_EQ(run_tool("--seeds 11:12 --out " + parts), 0);
  EXPECT_EQ(read_shard(parts), b) << "nothing added, the header unchanged";
}

TEST_F(GraspDataset, GivenAPartOfTheRangeMadeElsewhereThenMergeAppendsItsScenesOnceAndRefusesOtherSettings) {
  const std::string part = (dir / "part.zst").string(), shard = (dir / "shard.zst").string();
  const std::string settings = "--quick --antipodal 2 --perturbed 1 --random 1 --steps-per-view 10";
  ASSERT_EQ(run_tool(settings + " --seeds 11:12 --out " + part), 0);  // seed 11: a single object
  // The shard of seeds 10:12 takes seed 11 from the part without generating anything.
  ASSERT_EQ(run_tool(settings + " --seeds 10:12 --out " + shard + " --merge " + part), 0);
  const auto from_part = read_shard(part), merged = read_shard(shard);
  ASSERT_EQ(merged.size(), 2u);
  EXPECT_EQ(merged[0].at("seeds"), json::array({10, 12}));
  EXPECT_EQ(merged[1], from_part[1]) << "the scene record is copied as it is";
  ASSERT_EQ(run_tool(settings + " --seeds 10:12 --out " + shard + " --merge " + part), 0);
  EXPECT_EQ(read_shard(shard).size(), 2u) << "a scene already there is not appended twice";
  ASSERT_EQ(run_tool(settings + " --seeds 12:14 --out " + (dir / "other.zst").string() + " --merge " + part), 0);
  EXPECT_EQ(read_shard((dir / "other.zst").string()).size(), 1u) << "seeds outside the range stay out";
  EXPECT_NE(run_tool("--quick --antipodal 3 --seeds 10:12 --out " + (dir / "third.zst").string() + " --merge " + part), 0)
      << "other settings: refused";
  EXPECT_FALSE(std::filesystem::exists(dir / "third.zst")) << "a refused merge writes nothing";
}

}  // namespace
}  // namespace agdds::grasp_dataset
