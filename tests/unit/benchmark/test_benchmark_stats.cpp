// The benchmark's statistics on hand-computed cases, the dataset-scene check, and
// agdds_benchmark_report as a process.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "benchmark_stats.hpp"
#include "grasp_dataset_io.hpp"

namespace agdds::benchmark {
namespace {

using json = nlohmann::json;

json line(const std::string& method, int seed, const std::string& outcome, double p, double vs_s = 1, double total_s = 10) {
  json j{{"method", method}, {"seed", seed}, {"completed", outcome != "aborted"},
         {"times", {{"view_selection_s", vs_s}, {"total_s", total_s}, {"mapping_s", 5.0}}}};
  if (outcome == "aborted") j["failure"] = {{"phase", "active"}, {"reason", "view_selection is not running"}};
  else {
    j["outcome"] = outcome;
    j["p_success"] = p;
  }
  return j;
}

TEST(BenchmarkStats, WilsonIntervalMatchesTheTextbookValues) {
  const Interval a = wilson_interval(8, 10);  // 0.8 of 10: [0.490, 0.943]
  EXPECT_NEAR(a.low, 0.4902, 1e-3);
  EXPECT_NEAR(a.high, 0.9433, 1e-3);
  const Interval z = wilson_interval(0, 20);
  EXPECT_DOUBLE_EQ(z.low, 0.0);
  EXPECT_NEAR(z.high, 0.1611, 1e-3);
  EXPECT_DOUBLE_EQ(wilson_interval(0, 0).high, 1.0);
}

TEST(BenchmarkStats, ExactMcNemarIsTheTwoSidedBinomialTail) {
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(0, 0), 1.0);
  EXPECT_NEAR(mcnemar_exact_p(0, 5), 2.0 / 32, 1e-12);       // 2 * 0.5^5
  EXPECT_NEAR(mcnemar_exact_p(1, 9), 2.0 * 11 / 1024, 1e-12);  // 2 * (1 + 10) / 2^10
  EXPECT_DOUBLE_EQ(mcnemar_exact_p(5, 5), 1.0);
  EXPECT_NEAR(mcnemar_exact_p(40, 60), mcnemar_exact_p(60, 40), 1e-12);
  EXPECT_LT(mcnemar_exact_p(40, 60), 0.06);
  EXPECT_GT(mcnemar_exact_p(40, 60), 0.05);  // p = 0.0569 for 40 vs 60
}

TEST(BenchmarkStats, TableCountsOutcomesKeepsTheLastLinePerSeedAndPairsOnCommonSeeds) {
  std::vector<EpisodeLine> lines;
  for (const json& j : {line("activegrasp", 0, "success", 0.9), line("activegrasp", 1, "success", 0.7),
                        line("activegrasp", 2, "aborted", 0), line("activegrasp", 2, "drop", 0.6),  // re-run wins
                        line("activegrasp", 3, "invalid", 0), line("fixed", 0, "fail", 0.4, 0),
                        line("fixed", 1, "success", 0.8, 0), line("fixed", 2, "success", 0.5, 0)})
    lines.push_back(parse_episode_line(j));
  const auto rows = policy_table(lines);
  ASSERT_EQ(rows.size(), 2u);
  const PolicyRow& ag = rows[0];
  EXPECT_EQ(ag.policy, "activegrasp");
  EXPECT_EQ(ag.episodes, 4);
  EXPECT_EQ(ag.success, 2);
  EXPECT_EQ(ag.drop, 1);
  EXPECT_EQ(ag.invalid, 1);
  EXPECT_EQ(ag.not_completed, 0);
  EXPECT_DOUBLE_EQ(ag.sr, 0.5);
  EXPECT_EQ(ag.executed, 3);  // the invalid one executed nothing
  // 10 bins: 0.9 -> bin 9 (acc 1), 0.7 -> bin 7 (acc 1), 0.6 -> bin 6 (acc 0): (0.1 + 0.3 + 0.6) / 3
  EXPECT_NEAR(ag.ece, 1.0 / 3, 1e-12);
  EXPECT_DOUBLE_EQ(ag.auc, 1.0) << "both successes above the drop";
  EXPECT_NEAR(ag.view_selection_share, 0.1, 1e-12);
  EXPECT_NEAR(rows[1].mean_times.at("mapping_s"), 5.0, 1e-12);

  const auto pairs = paired_comparisons(lines, "activegrasp");
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].baseline, "fixed");
  EXPECT_EQ(pairs[0].common_seeds, 3);    // seed 3 only ran with activegrasp
  EXPECT_EQ(pairs[0].reference_wins, 1);  // seed 0
  EXPECT_EQ(pairs[0].baseline_wins, 1);   // seed 2
  EXPECT_NEAR(pairs[0].sr_difference, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(pairs[0].mcnemar_p, 1.0);

  json tagged = line("activegrasp", 0, "success", 0.9);
  tagged["tag"] = "n128";
  EXPECT_EQ(parse_episode_line(tagged).policy, "activegrasp-n128");
  tagged["min_grasp_width_m"] = 0.005;
  EXPECT_EQ(parse_episode_line(tagged).policy, "activegrasp-n128-minwidth5mm") << "another execution rule, another row";
  EXPECT_THROW(parse_episode_line(json{{"seed", 1}}), std::invalid_argument);
}

// Ctrl-C of a benchmark run writes the interrupted episode's line (completed false, interrupted
// true); it is no failure of the policy: tables leave it out, and the rerun's line counts.
TEST(BenchmarkStats, InterruptedEpisodesAreLeftOutOfTheTables) {
  json stopped = line("activegrasp", 3, "aborted", 0);
  stopped["interrupted"] = true;
  stopped["failure"] = {{"phase", "scene"}, {"reason", "arm_sim: interrupted by SIGTERM"}};
  std::vector<EpisodeLine> lines;
  for (const json& j : {line("activegrasp", 1, "success", 0.9), stopped, line("fixed", 1, "drop", 0.8),
                        line("fixed", 3, "success", 0.9)})
    lines.push_back(parse_episode_line(j));
  EXPECT_TRUE(lines[1].interrupted);
  std::vector<PolicyRow> rows = policy_table(lines);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].policy, "activegrasp");
  EXPECT_EQ(rows[0].episodes, 1);
  EXPECT_EQ(rows[0].not_completed, 0);
  EXPECT_DOUBLE_EQ(rows[0].sr, 1.0);
  const std::vector<PairedComparison> pairs = paired_comparisons(lines, "activegrasp");
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].common_seeds, 1) << "seed 3 has no activegrasp outcome";
  lines.push_back(parse_episode_line(line("activegrasp", 3, "drop", 0.7)));  // the resumed run
  rows = policy_table(lines);
  EXPECT_EQ(rows[0].episodes, 2);
  EXPECT_EQ(paired_comparisons(lines, "activegrasp")[0].common_seeds, 2);
}

TEST(BenchmarkStats, EachPolicyListsTheGraspModelsItsEpisodesRanWith) {
  json a = line("activegrasp", 0, "success", 0.9), b = line("activegrasp", 1, "drop", 0.6);
  json c = line("fixed", 0, "success", 0.8), aborted = line("fixed", 1, "aborted", 0);
  a["grasp_model"] = "fnv1a64:aaaa";
  b["grasp_model"] = "fnv1a64:bbbb";
  c["grasp_model"] = "fnv1a64:aaaa";
  aborted["grasp_model"] = "";  // failed before any grasp was sampled: names no model
  std::vector<EpisodeLine> lines;
  for (const json& j : {a, b, c, aborted, line("random", 0, "fail", 0.2)}) lines.push_back(parse_episode_line(j));
  EXPECT_EQ(lines[0].grasp_model, "fnv1a64:aaaa");
  EXPECT_EQ(lines[4].grasp_model, "") << "a line written before the field existed";
  const auto rows = policy_table(lines);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].grasp_models, (std::set<std::string>{"fnv1a64:aaaa", "fnv1a64:bbbb"}));
  EXPECT_EQ(rows[1].grasp_models, (std::set<std::string>{"fnv1a64:aaaa"}));
  EXPECT_EQ(rows[2].grasp_models, (std::set<std::string>{""}));
}

json pile_line(const std::string& method, int seed, const std::string& outcome, const std::string& scene, int objects) {
  json j = line(method, seed, outcome, 0.9);
  j["scene"] = scene;
  j["num_objects"] = objects;
  return j;
}

// The dataset generator's choices (agdds_grasp_dataset --list): seed 1 pile of 10 (train),
// 0 packed 5 (train), 8 pile 5 (validation), 9 pile 5 (test), 11 single (train).
TEST(BenchmarkStats, AnEpisodeOnTheSamePileAsADatasetSceneIsNamedWithItsSplit) {
  auto split = [](int seed, const std::string& scene, int objects) {
    return dataset_split(parse_episode_line(pile_line("activegrasp", seed, "success", scene, objects)));
  };
  EXPECT_EQ(split(1, "pile", 10), "train");
  EXPECT_EQ(split(1, "pile", 9), "") << "another object count makes another pile";
  EXPECT_EQ(split(0, "pile", 10), "") << "seed 0 is a packed scene in the dataset";
  EXPECT_EQ(split(0, "packed", 5), "train");
  EXPECT_EQ(split(8, "pile", 5), "validation");
  EXPECT_EQ(split(9, "pile", 5), "test");
  EXPECT_EQ(split(11, "single", 10), "train") << "a single-object episode makes one object whatever --objects says";
  EXPECT_EQ(dataset_split(parse_episode_line(line("activegrasp", 1, "success", 0.9))), "") << "no scene in the line";
  const grasp_dataset::SceneChoice held_out = grasp_dataset::scene_choice(1000001);  // split_of says "train"
  EXPECT_EQ(split(1000001, held_out.kind, held_out.objects), "") << "the held-out seed range is never in the training dataset";

  const std::vector<EpisodeLine> lines{parse_episode_line(pile_line("a", 1, "success", "pile", 10)),
                                       parse_episode_line(pile_line("a", 8, "success", "pile", 5)),
                                       parse_episode_line(pile_line("a", 9, "drop", "pile", 5)),
                                       parse_episode_line(pile_line("a", 2, "drop", "pile", 10))};
  const auto held = held_out_lines(lines);
  ASSERT_EQ(held.size(), 2u);
  EXPECT_EQ(held[0].seed, 9u);
  EXPECT_EQ(held[1].seed, 2u);
}

// A fresh folder for one report run ("" when it cannot be made).
std::string report_dir() {
  char tmpl[] = "/tmp/agdds-bench-report-XXXXXX";
  return mkdtemp(tmpl) ? std::string(tmpl) : std::string();
}

// Runs agdds_benchmark_report on dir/in into dir/out (its output in dir/log.txt); returns its exit
// status and, in `md`, the results.md it wrote.
int run_report(const std::string& dir, std::string& md, const std::string& extra = "") {
  const std::string cmd = std::string(AGDDS_BIN_BENCHMARK_REPORT) + " " + dir + "/in --out-dir " + dir + "/out " + extra +
                          " > " + dir + "/log.txt 2>&1";
  const int rc = std::system(cmd.c_str());
  std::ifstream in(dir + "/out/results.md");
  md.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return rc;
}

TEST(BenchmarkReport, SeedsThatAreDatasetScenesAreNamedAndTheTablesRepeatedWithoutThem) {
  const std::string dir = report_dir();
  ASSERT_FALSE(dir.empty());
  std::filesystem::create_directories(dir + "/in");
  std::ofstream(dir + "/in/seeds.jsonl") << pile_line("activegrasp", 1, "success", "pile", 10).dump() << "\n"
                                         << pile_line("fixed", 1, "drop", "pile", 10).dump() << "\n"
                                         << pile_line("activegrasp", 2, "drop", "pile", 10).dump() << "\n"
                                         << pile_line("fixed", 2, "success", "pile", 10).dump() << "\n"
                                         << pile_line("activegrasp", 3, "success", "pile", 10).dump() << "\n"
                                         << pile_line("fixed", 3, "success", "pile", 10).dump() << "\n";
  std::string text;
  ASSERT_EQ(run_report(dir, text), 0);
  EXPECT_NE(text.find("| activegrasp | 3 | 2 | 1 |"), std::string::npos) << "the whole table first:\n" << text;
  const auto held = text.find("## Held-out piles only");
  ASSERT_NE(held, std::string::npos) << text;
  EXPECT_NE(text.find("1 seed (1 (train)) makes the same pile", held), std::string::npos) << text;
  EXPECT_NE(text.find("| activegrasp | 2 | 1 | 1 |", held), std::string::npos) << "seeds 2 and 3 only:\n" << text;
  EXPECT_NE(text.find("| fixed | 2 | 2 | 0 |", held), std::string::npos) << text;
  EXPECT_NE(text.find("| fixed | 2 | 0 | 1 |", held), std::string::npos) << "held-out paired row:\n" << text;
  EXPECT_NE(text.find("![SR (every seed / held-out piles)](sr.png)"), std::string::npos) << text;
  EXPECT_GT(std::filesystem::file_size(dir + "/out/sr.png"), 1000u);
  std::ifstream js(dir + "/out/results.json");
  const json j = json::parse(js);
  ASSERT_EQ(j.at("dataset_scenes").size(), 1u);
  EXPECT_EQ(j.at("dataset_scenes")[0].at("seed"), 1);
  EXPECT_EQ(j.at("held_out").at("policies")[0].at("episodes"), 2);
}

TEST(BenchmarkReport, TwoShardsMergeIntoOneTableWithPlots) {
  const std::string dir = report_dir();
  ASSERT_FALSE(dir.empty());
  std::filesystem::create_directories(dir + "/in/a");
  std::ofstream(dir + "/in/a/seeds_0_2.jsonl") << line("activegrasp", 0, "success", 0.9).dump() << "\n"
                                               << line("fixed", 0, "drop", 0.3).dump() << "\n";
  std::ofstream(dir + "/in/seeds_2_4.jsonl") << line("activegrasp", 2, "success", 0.8).dump() << "\n"
                                             << "{not json\n"
                                             << line("fixed", 2, "success", 0.6).dump() << "\n";
  std::string text;
  ASSERT_EQ(run_report(dir, text), 0);
  EXPECT_NE(text.find("| activegrasp | 2 | 2 | 0 | 0 | 0 | 0 | 100.0 %"), std::string::npos) << text;
  EXPECT_NE(text.find("| fixed | 2 | 1 | 1 | 0 | 0 | 0 | 50.0 %"), std::string::npos) << text;
  EXPECT_NE(text.find("| fixed | 2 | 1 | 0 |"), std::string::npos) << "paired row:\n" << text;
  EXPECT_NE(text.find("per policy: activegrasp not recorded; fixed not recorded."), std::string::npos) << text;
  EXPECT_EQ(text.find("grasp models (or some"), std::string::npos) << "one (unrecorded) model only:\n" << text;
  EXPECT_EQ(text.find("Held-out piles"), std::string::npos) << "lines without a scene are no dataset scene:\n" << text;
  for (const char* png : {"sr.png", "times.png", "reliability.png"})
    EXPECT_GT(std::filesystem::file_size(dir + "/out/" + png), 1000u) << png;
  std::ifstream log(dir + "/log.txt");
  const std::string l((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(l.find("seeds_2_4.jsonl:2 skipped"), std::string::npos) << l;
}

// An ablation on fewer seeds than the main table: --seeds keeps every table to the same seeds.
TEST(BenchmarkReport, SeedsRestrictEveryTableToThatRange) {
  const std::string dir = report_dir();
  ASSERT_FALSE(dir.empty());
  std::filesystem::create_directories(dir + "/in");
  std::ofstream out(dir + "/in/lines.jsonl");
  for (int seed = 0; seed < 6; ++seed) {
    out << line("activegrasp", seed, seed < 3 ? "success" : "drop", 0.9).dump() << "\n";
    if (seed < 3) out << line("activegrasp-n128", seed, seed == 0 ? "drop" : "success", 0.8).dump() << "\n";
  }
  out.close();
  std::string text;
  ASSERT_EQ(run_report(dir, text), 0);
  EXPECT_NE(text.find("| activegrasp | 6 | 3 | 3 |"), std::string::npos) << "all seeds:\n" << text;
  ASSERT_EQ(run_report(dir, text, "--seeds 0:3"), 0);
  EXPECT_NE(text.find("Seeds 0 to 2 only (`--seeds 0:3`): 6 of 9 lines."), std::string::npos) << text;
  EXPECT_NE(text.find("| activegrasp | 3 | 3 | 0 |"), std::string::npos) << "seeds 0-2 only:\n" << text;
  EXPECT_NE(text.find("| activegrasp-n128 | 3 | 2 | 1 |"), std::string::npos) << text;
  std::ifstream js(dir + "/out/results.json");
  EXPECT_EQ(json::parse(js).at("seeds"), "0:3");
  for (const char* bad : {"--seeds 3:3", "--seeds 4", "--seeds 2:1", "--seeds 1:2x", "--seeds 10:20"}) {
    EXPECT_NE(run_report(dir, text, bad), 0) << bad;
    std::ifstream log(dir + "/log.txt");
    const std::string l((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    const bool says_why = l.find("--seeds wants FIRST:END") != std::string::npos ||
                          l.find("no episode lines of seeds 10:20") != std::string::npos;
    EXPECT_TRUE(says_why) << bad << ": " << l;
  }
}

}  // namespace
}  // namespace agdds::benchmark
