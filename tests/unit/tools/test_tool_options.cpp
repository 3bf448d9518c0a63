// The tools as a newcomer runs them (std::system on the binaries): an output folder that does not
// exist is created (or the run fails at once saying why, exit 1) instead of printing success and
// writing nothing; an option that means nothing without another one is refused; --help says what
// a default does.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "agdds/splat/ply_io.hpp"

namespace agdds {
namespace {

namespace fs = std::filesystem;

class ToolOptions : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("agdds_tool_options_" + std::to_string(static_cast<long>(::getpid())) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs `command` with stdout and stderr into output_; returns the exit code (-1: no exit).
  int run(const std::string& command) {
    const fs::path log = dir_ / "log.txt";
    const int status = std::system((command + " > '" + log.string() + "' 2>&1 < /dev/null").c_str());
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    output_ = text.str();
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  fs::path dir_;
  std::string output_;
};

TEST_F(ToolOptions, ScenePicturesCreatesAMissingOutputFolderAndFailsClearlyWhenItCannot) {
  std::ofstream(dir_ / "a_file") << "x";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(run(std::string(AGDDS_BIN_SCENE_PICTURES) + " --out '" + (dir_ / "a_file" / "sub").string() + "'"), 1) << output_;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5)) << "refused before the settling";
  EXPECT_NE(output_.find("cannot create the output folder"), std::string::npos) << output_;
  EXPECT_EQ(output_.find("valid depth"), std::string::npos) << "no success line:\n" << output_;

  const fs::path out = dir_ / "missing" / "deeper";
  ASSERT_EQ(run(std::string(AGDDS_BIN_SCENE_PICTURES) + " --width 80 --height 60 --out '" + out.string() + "'"), 0) << output_;
  for (const char* name : {"wrist_rgb.png", "wrist_depth.png", "wrist_target_mask.png", "overview_rgb.png",
                           "overview_depth.png", "overview_target_mask.png"})
    EXPECT_TRUE(fs::exists(out / name)) << name << "\n" << output_;
}

TEST_F(ToolOptions, MapRenderCreatesTheFolderOfItsOutput) {
  splat::GaussianMap map;
  map.set_zero(1);
  map.means.row(0) << 0.5f, 0.0f, 0.0f;
  map.log_scales(0) = std::log(0.02f);
  map.opacity_logits(0) = 3.0f;
  const fs::path ply = dir_ / "one.ply";
  splat::write_3dgs_ply(ply.string(), map);
  const fs::path png = dir_ / "missing" / "folder" / "view.png";
  ASSERT_EQ(run(std::string(AGDDS_BIN_MAP_RENDER) + " '" + ply.string() + "' --width 32 --height 24 --threads 1 -o '" +
                png.string() + "'"),
            0)
      << output_;
  EXPECT_TRUE(fs::exists(png)) << output_;

  std::ofstream(dir_ / "a_file") << "x";
  EXPECT_EQ(run(std::string(AGDDS_BIN_MAP_RENDER) + " '" + ply.string() + "' -o '" + (dir_ / "a_file" / "v.png").string() + "'"),
            1)
      << output_;
  EXPECT_NE(output_.find("cannot create the folder"), std::string::npos) << output_;
}

TEST_F(ToolOptions, LabelGraspsRefusesAnExistingOutBeforeSettlingAndPictureCountNeedsPictures) {
  const fs::path out = dir_ / "labels.jsonl";
  std::ofstream(out) << "{\"type\":\"header\"}\n";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(run(std::string(AGDDS_BIN_LABEL_GRASPS) + " --out '" + out.string() + "'"), 1) << output_;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(3)) << "refused only after the settling:\n" << output_;
  EXPECT_NE(output_.find("exists: pass --resume"), std::string::npos) << output_;
  EXPECT_EQ(output_.find("settled"), std::string::npos) << output_;

  EXPECT_NE(run(std::string(AGDDS_BIN_LABEL_GRASPS) + " --out '" + (dir_ / "new.jsonl").string() + "' --picture-count 3"), 0)
      << output_;
  EXPECT_NE(output_.find("--pictures"), std::string::npos) << output_;
  EXPECT_FALSE(fs::exists(dir_ / "new.jsonl"));

  // --pictures alone draws a stated default number of candidates (it used to be 0: none).
  ASSERT_EQ(run(std::string(AGDDS_BIN_LABEL_GRASPS) + " --help"), 0) << output_;
  const size_t at = output_.find("--picture-count");
  ASSERT_NE(at, std::string::npos) << output_;
  EXPECT_NE(output_.substr(at, output_.find('\n', at) - at).find("=8"), std::string::npos) << output_;
}

TEST_F(ToolOptions, StatusServiceNeedsCommand) {
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(run(std::string(AGDDS_BIN_STATUS) + " --domain 231 --listen-s 3 --service arm_sim"), 0) << output_;
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2)) << "refused without listening";
  EXPECT_NE(output_.find("--command"), std::string::npos) << output_;
  EXPECT_EQ(output_.find("| service |"), std::string::npos) << "no table:\n" << output_;
}

TEST_F(ToolOptions, RecordHelpSaysWhereTheDefaultOutputGoes) {
  ASSERT_EQ(run(std::string(AGDDS_BIN_RECORD) + " --help"), 0) << output_;
  EXPECT_NE(output_.find("./recording_<YYYYmmdd_HHMMSS>.mcap"), std::string::npos) << output_;
}

}  // namespace
}  // namespace agdds
