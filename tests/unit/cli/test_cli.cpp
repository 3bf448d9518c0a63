// common/cli parses as CLI11 does: values of each bound type, checks that refuse with CLI11's
// non-zero exit code, --help with 0, lists split at a delimiter, options that need another,
// counted flags, subcommands that take their parent's options, and the last value winning.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "agdds/cli/cli.hpp"

namespace agdds::cli {
namespace {

// Parses `args` (after the program name); the exit code, or -1 to go on.
int parse(App& app, std::vector<std::string> args) {
  args.insert(args.begin(), "prog");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const auto code = app.parse(static_cast<int>(argv.size()), argv.data());
  testing::internal::GetCapturedStdout();
  testing::internal::GetCapturedStderr();
  return code ? *code : -1;
}

TEST(Cli, ValuesOfEachKindAreParsedAndChecked) {
  int threads = 2;
  double voxel = 0.01;
  std::string kind = "pile";
  unsigned long seed = 0;
  std::vector<double> eye;
  bool quick = false;
  App app{"test"};
  app.add_option("--threads", threads)->check(Range(1, 64));
  app.add_option("--voxel-m", voxel)->check(Range(0.0005, 0.2));
  app.add_option("--kind", kind)->check(IsMember({"pile", "packed"}));
  app.add_option("--seed", seed);
  app.add_option("--eye", eye)->delimiter(',')->expected(3);
  app.add_flag("--quick", quick);
  EXPECT_EQ(parse(app, {"--threads", "8", "--voxel-m", "0.002", "--kind", "packed", "--seed", "18446744073709551615",
                        "--eye", "0.5,-0.25,1", "--quick"}),
            -1);
  EXPECT_EQ(threads, 8);
  EXPECT_DOUBLE_EQ(voxel, 0.002);
  EXPECT_EQ(kind, "packed");
  EXPECT_EQ(seed, 18446744073709551615ul);
  EXPECT_EQ(eye, (std::vector<double>{0.5, -0.25, 1}));
  EXPECT_TRUE(quick);
  EXPECT_EQ(app.count("--threads"), 1u);
  EXPECT_EQ(app.count("--kind"), 1u);
}

TEST(Cli, BadValuesAndHelpGiveCli11sExitCodes) {
  int threads = 2;
  std::string kind = "pile";
  double lambda = 1e-4;
  App app{"test"};
  app.add_option("--threads", threads)->check(Range(1, 64));
  app.add_option("--kind", kind)->check(IsMember({"pile", "packed"}));
  app.add_option("--lambda", lambda)->check(PositiveNumber);
  {
    App a{"test"};
    int t = 0;
    a.add_option("--threads", t)->check(Range(1, 64));
    EXPECT_GT(parse(a, {"--threads", "65"}), 0) << "out of range";
  }
  {
    App a{"test"};
    int t = 0;
    a.add_option("--threads", t)->check(Range(1, 64));
    EXPECT_GT(parse(a, {"--threads", "2.5"}), 0) << "not an integer";
  }
  {
    App a{"test"};
    std::string k;
    a.add_option("--kind", k)->check(IsMember({"pile", "packed"}));
    EXPECT_GT(parse(a, {"--kind", "heap"}), 0);
  }
  {
    App a{"test"};
    double l = 1;
    a.add_option("--lambda", l)->check(PositiveNumber);
    EXPECT_GT(parse(a, {"--lambda", "0"}), 0);
  }
  {
    App a{"test"};
    std::string f;
    a.add_option("--model", f)->check(ExistingFile)->required();
    EXPECT_GT(parse(a, {"--model", "/nonexistent/file"}), 0);
    App b{"test"};
    b.add_option("--model", f)->check(ExistingFile)->required();
    EXPECT_GT(parse(b, {}), 0) << "required";
  }
  EXPECT_EQ(parse(app, {"--help"}), 0);
  EXPECT_GT(parse(app, {"--no-such-option"}), 0);
}

TEST(Cli, NeedsCountedFlagsSubcommandsAndTheLastValue) {
  {
    App app{"test"};
    std::string command, service;
    Option* c = app.add_option("--command", command);
    app.add_option("--service", service)->needs(c);
    EXPECT_GT(parse(app, {"--service", "x"}), 0) << "--service needs --command";
  }
  {
    App app{"test"};
    int verbose = 0;
    app.add_flag("-v", verbose);
    EXPECT_EQ(parse(app, {"-v", "-v", "-v"}), -1);
    EXPECT_EQ(verbose, 3);
  }
  {
    App app{"test"};
    app.require_subcommand(1);
    int domain = 0, count = 0;
    app.add_option("--domain", domain);
    App* run = app.add_subcommand("run", "measure");
    App* echo = app.add_subcommand("echo", "respond");
    run->add_option("--count", count)->check(PositiveNumber);
    run->fallthrough();
    EXPECT_EQ(parse(app, {"run", "--count", "5", "--domain", "7"}), -1);
    EXPECT_TRUE(run->parsed());
    EXPECT_FALSE(echo->parsed());
    EXPECT_EQ(count, 5);
    EXPECT_EQ(domain, 7);
    App none{"test"};
    none.require_subcommand(1);
    none.add_subcommand("run", "measure");
    EXPECT_GT(parse(none, {}), 0) << "a subcommand is required";
  }
  {
    App app{"test"};
    app.last_value_wins();
    int seed = 0;
    app.add_option("--seed", seed);
    EXPECT_EQ(parse(app, {"--seed", "1", "--seed", "2"}), -1);
    EXPECT_EQ(seed, 2);
  }
  {
    App app{"test"};
    int domain = -1;
    std::vector<std::string> seen;
    app.add_option_function<int>("--domain", [&](const int& d) { domain = d; });
    std::string method;
    app.add_option("--method", method)->each([&](const std::string& v) { seen.push_back(v); });
    EXPECT_EQ(parse(app, {"--domain", "9", "--method", "fixed"}), -1);
    EXPECT_EQ(domain, 9);
    EXPECT_EQ(seen, (std::vector<std::string>{"fixed"}));
  }
}

}  // namespace
}  // namespace agdds::cli
