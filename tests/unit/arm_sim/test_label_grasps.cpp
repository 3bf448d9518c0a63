// agdds_label_grasps as a process: deterministic labels, resuming an interrupted file, refusing
// to mix files.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace agdds {
namespace {

std::vector<nlohmann::json> read_lines(const std::string& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("cpu_s");  // the only field that depends on the machine
    out.push_back(j);
  }
  return out;
}

int run(const std::string& args) {
  const std::string cmd = std::string(AGDDS_BIN_LABEL_GRASPS) + " " + args + " > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

class LabelGrasps : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() /
          ("agdds_label_grasps_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
           std::to_string(static_cast<long>(::getpid())));
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::filesystem::path dir;
  const std::string scene = "--kind single --seed 3 --candidates 3";
};

TEST_F(LabelGrasps, GivenAnInterruptedRunThenResumingGivesTheSameLabelsAsOneRun) {
  const std::string whole = (dir / "whole.jsonl").string(), parts = (dir / "parts.jsonl").string();
  ASSERT_EQ(run(scene + " --out " + whole + " --pictures " + (dir / "png").string() + " --picture-count 1"), 0);
  ASSERT_EQ(run(scene + " --limit 1 --out " + parts), 0);
  // A run killed while writing leaves half a line: resuming cuts it off.
  { std::ofstream(parts, std::ios::app) << "{\"type\":\"label\",\"ind"; }
  ASSERT_EQ(run(scene + " --resume --out " + parts), 0);
  const auto a = read_lines(whole), b = read_lines(parts);
  ASSERT_EQ(a.size(), 4u);  // header + 3 labels
  EXPECT_EQ(a, b);
  EXPECT_EQ(a[0]["type"], "header");
  for (size_t i = 1; i < a.size(); ++i) {
    EXPECT_EQ(a[i]["index"], static_cast<int>(i - 1));
    const std::string outcome = a[i]["outcome"];
    EXPECT_TRUE(outcome == "success" || outcome == "drop" || outcome == "fail") << outcome;
    EXPECT_GE(a[i]["final_width_m"].get<double>(), 0.0);
    EXPECT_LE(a[i]["final_width_m"].get<double>(), 0.0801);
    EXPECT_EQ(a[i]["world_T_tcp"]["quaternion_wxyz"].size(), 4u);
    // Whether the arm can execute it, with the reason when not.
    ASSERT_TRUE(a[i]["arm_executable"].is_boolean());
    EXPECT_EQ(a[i]["arm_executable"].get<bool>(), a[i]["arm_reason"].get<std::string>().empty()) << a[i]["arm_reason"];
  }
  // One before/after picture.
  int pngs = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir / "png")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, 1);
}

TEST_F(LabelGrasps, GivenAnExistingFileThenItIsNotOverwrittenOrMixedWithAnotherScene) {
  const std::string file = (dir / "labels.jsonl").string();
  ASSERT_EQ(run(scene + " --limit 0 --out " + file), 0);
  EXPECT_NE(run(scene + " --limit 0 --out " + file), 0);  // exists, no --resume
  EXPECT_NE(run("--kind single --seed 4 --candidates 3 --resume --limit 0 --out " + file), 0);  // other scene
  EXPECT_EQ(run(scene + " --resume --limit 0 --out " + file), 0);
  EXPECT_EQ(read_lines(file).size(), 1u);
  EXPECT_NE(run(scene + " --kind box --out " + (dir / "x.jsonl").string()), 0);
}

}  // namespace
}  // namespace agdds
