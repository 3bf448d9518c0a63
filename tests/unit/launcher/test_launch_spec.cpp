#include <gtest/gtest.h>

#include <filesystem>

#include <fstream>

#include "launch_spec.hpp"

namespace agdds::launch {
namespace {

std::string write_spec(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(LaunchSpec, ParsesServicesArgumentsTimeoutsAndTheJob) {
  const auto spec = load_launch_spec(write_spec("ok.yaml", R"(
name: demo
services:
  - name: arm_sim
    executable: arm_sim_service
    args: ["--width", "160"]
    ready_timeout_s: 12
  - executable: other
job:
  executable: orchestrator
  args: ["--out", "${RUN_DIR}/x"]
)"));
  EXPECT_EQ(spec.name, "demo");
  ASSERT_EQ(spec.services.size(), 2u);
  EXPECT_EQ(spec.services[0].name, "arm_sim");
  EXPECT_EQ(spec.services[0].args, (std::vector<std::string>{"--width", "160"}));
  EXPECT_DOUBLE_EQ(spec.services[0].ready_timeout_s, 12.0);
  EXPECT_EQ(spec.services[1].name, "other") << "the name defaults to the executable";
  ASSERT_TRUE(spec.has_job);
  EXPECT_EQ(spec.job.executable, "orchestrator");
}

TEST(LaunchSpec, RestartPolicyPerServiceWithItsLimits) {
  const auto spec = load_launch_spec(write_spec("restart.yaml", R"(
services:
  - name: a
    executable: x
    restart: on-failure
    max_restarts: 5
    restart_delay_s: 0.25
  - name: b
    executable: y
)"));
  EXPECT_EQ(spec.services[0].restart, ProcessSpec::Restart::kOnFailure);
  EXPECT_EQ(spec.services[0].max_restarts, 5);
  EXPECT_DOUBLE_EQ(spec.services[0].restart_delay_s, 0.25);
  EXPECT_EQ(spec.services[1].restart, ProcessSpec::Restart::kNever) << "never by default";
  auto error_of = [](const std::string& text) {
    try {
      load_launch_spec(write_spec("bad_restart.yaml", text));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(error_of("services:\n  - {name: a, executable: x, restart: always}\n").find("'never' or 'on-failure'"),
            std::string::npos);
  EXPECT_NE(error_of("services:\n  - {name: a, executable: x, max_restarts: -1}\n").find("max_restarts must be in 0..1000"),
            std::string::npos);
  EXPECT_NE(error_of("services:\n  - {name: a, executable: x, restart_delay_s: -2}\n").find("restart_delay_s"),
            std::string::npos);
  EXPECT_NE(error_of("job: {executable: o, restart: on-failure}\n").find("are for services"), std::string::npos);
}

TEST(LaunchSpec, ErrorsNameTheFileAndTheProblem) {
  const auto no_exe = write_spec("no_exe.yaml", "services:\n  - name: a\n");
  try {
    load_launch_spec(no_exe);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_exe.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("executable"), std::string::npos) << e.what();
  }
  const auto twice = write_spec("twice.yaml", "services:\n  - {name: a, executable: x}\n  - {name: a, executable: y}\n");
  EXPECT_THROW(load_launch_spec(twice), std::runtime_error);
  EXPECT_THROW(load_launch_spec(write_spec("empty.yaml", "name: nothing\n")), std::runtime_error);
  EXPECT_THROW(load_launch_spec(write_spec("bad.yaml", "services: [\n")), std::runtime_error);
  EXPECT_THROW(load_launch_spec("/nonexistent/spec.yaml"), std::runtime_error);
}

// A misspelled key used to be ignored (its default used, silently): it must fail, naming the key,
// where it is and the closest known key.
TEST(LaunchSpec, UnknownKeysFailNamingTheKeyThePlaceAndTheClosestKey) {
  auto message = [](const std::string& path) -> std::string {
    try {
      load_launch_spec(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(loaded without an error)";
  };
  const std::string timeout = message(write_spec("timeout.yaml", R"(
services:
  - name: arm_sim
    executable: arm_sim_service
    ready_timout_s: 60
)"));
  EXPECT_NE(timeout.find("timeout.yaml"), std::string::npos) << timeout;
  EXPECT_NE(timeout.find("'ready_timout_s'"), std::string::npos) << timeout;
  EXPECT_NE(timeout.find("arm_sim"), std::string::npos) << "names the service: " << timeout;
  EXPECT_NE(timeout.find("did you mean 'ready_timeout_s'?"), std::string::npos) << timeout;

  const std::string arg = message(write_spec("arg.yaml", R"(
services:
  - {name: a, executable: x}
job:
  executable: orchestrator
  arg: ["--episodes", "1"]
)"));
  EXPECT_NE(arg.find("job"), std::string::npos) << arg;
  EXPECT_NE(arg.find("'arg'"), std::string::npos) << arg;
  EXPECT_NE(arg.find("did you mean 'args'?"), std::string::npos) << arg;

  const std::string top = message(write_spec("top.yaml", "name: x\nservice:\n  - {executable: y}\n"));
  EXPECT_NE(top.find("'service'"), std::string::npos) << top;
  EXPECT_NE(top.find("did you mean 'services'?"), std::string::npos) << top;

  const std::string far = message(write_spec("far.yaml", "services:\n  - {executable: y, colour: red}\n"));
  EXPECT_NE(far.find("'colour'"), std::string::npos) << far;
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << "no suggestion for a key like none: " << far;
  EXPECT_NE(far.find("ready_timeout_s"), std::string::npos) << "the known keys are listed: " << far;
}

TEST(LaunchSpec, TheShippedSpecsLoad) {
  int specs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(AGDDS_SOURCE_DIR) + "/deploy/launch")) {
    if (entry.path().extension() != ".yaml") continue;
    ++specs;
    EXPECT_NO_THROW(load_launch_spec(entry.path().string())) << entry.path();
  }
  EXPECT_GE(specs, 6) << "episode, benchmark, benchmark-quick and the three LAN hosts";
}

TEST(LaunchSpec, ExpandsKnownVariablesAndRejectsUnknownOnes) {
  const std::vector<std::pair<std::string, std::string>> vars{{"RUN_DIR", "/tmp/r"}, {"BIN_DIR", "/b"}};
  EXPECT_EQ(expand("${RUN_DIR}/episode", vars), "/tmp/r/episode");
  EXPECT_EQ(expand("a${BIN_DIR}b${RUN_DIR}", vars), "a/bb/tmp/r");
  EXPECT_EQ(expand("plain", vars), "plain");
  EXPECT_THROW(expand("${NOPE}", vars), std::runtime_error);
  EXPECT_THROW(expand("${RUN_DIR", vars), std::runtime_error);
}

}  // namespace
}  // namespace agdds::launch
