// agdds_benchmark_report: the benchmark's tables and plots from episode lines (JSON Lines that the
// orchestrator's --results writes; files or folders of *.jsonl, shards merge). Writes results.md
// (the seed's Table 4 per policy with how well p_S ranks the executed grasps, paired comparisons against the reference, ablation rows, time per
// module), results.json, sr.png (SR per policy with 95 % Wilson intervals), times.png (mean time
// per module per policy) and reliability.png (p_S of the reference policy's executed grasps).
// When some seeds make the same pile as a train or validation scene of the grasp dataset, results.md
// names them and repeats the tables over the other (held-out) seeds. --seeds FIRST:END restricts
// everything to those seeds (an ablation on 50 seeds against a main table of 100).
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "agdds/cli/cli.hpp"
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "agdds/grasp_eval/grasp_drawing.hpp"
#include "agdds/grasp_eval/grasp_eval_metrics.hpp"
#include "agdds/image_io/image_io.hpp"
#include "benchmark_stats.hpp"

namespace {

namespace fs = std::filesystem;
using namespace agdds::benchmark;
using json = nlohmann::json;

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof(b), f, v);
  return b;
}

std::vector<EpisodeLine> read_lines(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const auto& in : inputs) {
    if (fs::is_directory(in)) {
      for (const auto& e : fs::recursive_directory_iterator(in))
        if (e.path().extension() == ".jsonl") files.push_back(e.path().string());
    } else {
      files.push_back(in);
    }
  }
  std::sort(files.begin(), files.end());
  std::vector<EpisodeLine> lines;
  for (const auto& f : files) {
    std::ifstream in(f);
    int n = 0;
    for (std::string s; std::getline(in, s); ++n) {
      if (s.empty()) continue;
      try {
        lines.push_back(parse_episode_line(json::parse(s)));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s:%d skipped: %s\n", f.c_str(), n + 1, e.what());
      }
    }
  }
  return lines;
}

cv::Mat blank(int w, int h) { return cv::Mat(h, w, CV_8UC3, cv::Scalar(255, 255, 255)); }
void text(cv::Mat& m, const std::string& s, int x, int y, double scale = 0.45) {
  cv::putText(m, s, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}
void write(const cv::Mat& m, const std::string& path) {
  agdds::image_io::write_png(path, {m.cols, m.rows, std::vector<std::uint8_t>(m.data, m.data + m.total() * 3)});
}

int text_width(const std::string& s, double scale = 0.4) {
  int baseline = 0;
  return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &baseline).width;
}
// Horizontal room per bar: the bar and a gap, or the widest policy name under it (names are
// whole: ablation tags make them long).
int column_width(const std::vector<PolicyRow>& rows, int bar, int gap) {
  int w = bar + gap;
  for (const auto& r : rows) w = std::max(w, text_width(r.policy) + 12);
  return w;
}
// Draws s centred on x.
void centred_text(cv::Mat& m, const std::string& s, int x, int y) { text(m, s, x - text_width(s) / 2, y, 0.4); }

// One SR bar with its 95 % interval, from x to x + width.
void sr_bar(cv::Mat& m, const PolicyRow& r, int x, int width, int top, int h, const cv::Scalar& colour) {
  const int y = top + h - static_cast<int>(h * r.sr);
  cv::rectangle(m, cv::Point(x, y), cv::Point(x + width, top + h), colour, cv::FILLED);
  const int lo = top + h - static_cast<int>(h * r.sr_ci.low), hi = top + h - static_cast<int>(h * r.sr_ci.high);
  const int mid = x + width / 2, whisker = std::min(8, width / 3);
  cv::line(m, cv::Point(mid, lo), cv::Point(mid, hi), cv::Scalar(0, 0, 0), 2);
  cv::line(m, cv::Point(mid - whisker, lo), cv::Point(mid + whisker, lo), cv::Scalar(0, 0, 0), 2);
  cv::line(m, cv::Point(mid - whisker, hi), cv::Point(mid + whisker, hi), cv::Scalar(0, 0, 0), 2);
}

// SR per policy, bars with the 95 % interval; with `held` (the tables over the held-out piles),
// each policy's held-out bar stands beside its bar over every seed.
void plot_sr(const std::vector<PolicyRow>& rows, const std::vector<PolicyRow>& held, const std::string& path) {
  const int bar = 60, gap = 30, left = 50, top = 30, h = 300;
  const cv::Scalar all_colour(70, 130, 200), held_colour(230, 150, 60);  // RGB (write_png): blue, orange
  const int col = column_width(rows, bar, gap);
  const std::string title = "success rate per policy (95% Wilson interval)";
  const int legend = held.empty() ? 0 : 20;
  cv::Mat m = blank(std::max(left + static_cast<int>(rows.size()) * col + gap, left + text_width(title, 0.45) + 10),
                    top + h + 70 + legend);
  for (int t = 0; t <= 10; t += 2) {
    const int y = top + h - h * t / 10;
    cv::line(m, cv::Point(left, y), cv::Point(m.cols - 10, y), cv::Scalar(225, 225, 225));
    text(m, fmt("%.1f", t / 10.0), 10, y + 4, 0.4);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int x = left + (col - bar) / 2 + static_cast<int>(i) * col;
    const auto h_row = std::find_if(held.begin(), held.end(), [&](const PolicyRow& r) { return r.policy == rows[i].policy; });
    std::string label = fmt("%.0f%%", 100 * rows[i].sr) + " n=" + std::to_string(rows[i].episodes);
    if (h_row == held.end()) {
      sr_bar(m, rows[i], x, bar, top, h, all_colour);
    } else {
      sr_bar(m, rows[i], x, bar / 2 - 2, top, h, all_colour);
      sr_bar(m, *h_row, x + bar / 2 + 2, bar / 2 - 2, top, h, held_colour);
      label = fmt("%.0f", 100 * rows[i].sr) + " / " + fmt("%.0f%%", 100 * h_row->sr);
    }
    centred_text(m, rows[i].policy, x + bar / 2, top + h + 18);
    centred_text(m, label, x + bar / 2, top + h + 36);
  }
  if (!held.empty()) {
    const int y = top + h + 62;
    cv::rectangle(m, cv::Point(left, y - 10), cv::Point(left + 12, y + 2), all_colour, cv::FILLED);
    text(m, "every seed", left + 18, y, 0.4);
    cv::rectangle(m, cv::Point(left + 110, y - 10), cv::Point(left + 122, y + 2), held_colour, cv::FILLED);
    text(m, "held-out piles (no dataset train/validation scene)", left + 128, y, 0.4);
  }
  text(m, title, left, 20);
  write(m, path);
}

// Mean seconds per module, a stacked bar per policy.
void plot_times(const std::vector<PolicyRow>& rows, const std::string& path) {
  const std::vector<std::pair<std::string, cv::Scalar>> modules{
      {"scene_reset_s", {180, 180, 180}}, {"camera_moves_s", {90, 170, 90}}, {"mapping_s", {200, 120, 60}},
      {"inference_s", {60, 90, 210}},     {"view_selection_s", {40, 40, 200}}, {"execution_s", {160, 60, 160}}};
  double most = 1;
  for (const auto& r : rows) most = std::max(most, r.mean_times.count("total_s") ? r.mean_times.at("total_s") : 0.0);
  const int bar = 60, gap = 30, left = 60, top = 45, h = 300;  // room for the title above the tallest bar's total
  const int column = column_width(rows, bar, gap);
  cv::Mat m = blank(left + static_cast<int>(rows.size()) * column + 170, top + h + 50);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const int x = left + (column - bar) / 2 + static_cast<int>(i) * column;
    double acc = 0;
    for (const auto& [k, col] : modules) {
      const double v = rows[i].mean_times.count(k) ? rows[i].mean_times.at(k) : 0.0;
      const int y0 = top + h - static_cast<int>(h * acc / most), y1 = top + h - static_cast<int>(h * (acc + v) / most);
      cv::rectangle(m, cv::Point(x, y1), cv::Point(x + bar, y0), col, cv::FILLED);
      acc += v;
    }
    centred_text(m, rows[i].policy, x + bar / 2, top + h + 18);
    centred_text(m, fmt("%.0f s", acc), x + bar / 2, top + h - static_cast<int>(h * acc / most) - 5);
  }
  int y = top + 10;
  for (const auto& [k, col] : modules) {
    const int x = m.cols - 160;
    cv::rectangle(m, cv::Point(x, y - 10), cv::Point(x + 12, y + 2), col, cv::FILLED);
    text(m, k.substr(0, k.size() - 2), x + 18, y, 0.4);
    y += 20;
  }
  text(m, "mean wall seconds per module and episode", left, 20);
  write(m, path);
}

void write_policy_table(std::ofstream& md, const std::vector<PolicyRow>& rows) {
  md << "| policy | episodes | Success | Drop | Fail | Invalid | not completed | SR (95 % CI) | ECE (executed) | AUC of p_S (executed) | view selection share |\n"
     << "|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|\n";
  for (const auto& r : rows)
    md << "| " << r.policy << " | " << r.episodes << " | " << r.success << " | " << r.drop << " | " << r.fail << " | "
       << r.invalid << " | " << r.not_completed << " | " << fmt("%.1f %%", 100 * r.sr) << " ("
       << fmt("%.1f", 100 * r.sr_ci.low) << "-" << fmt("%.1f", 100 * r.sr_ci.high) << ") | "
       << (r.executed ? fmt("%.3f", r.ece) : "-") << " (n=" << r.executed << ") | "
       << (std::isnan(r.auc) ? std::string("-") : fmt("%.2f", r.auc)) << " | "
       << fmt("%.1f %%", 100 * r.view_selection_share) << " |\n";
}

void write_paired_table(std::ofstream& md, const std::vector<PairedComparison>& pairs, const std::string& reference,
                        const std::string& heading) {
  if (pairs.empty()) return;
  md << "\n## " << heading << "\n\n"
     << "| baseline | seeds | " << reference << " wins | baseline wins | SR difference | exact McNemar p |\n"
     << "|---|---:|---:|---:|---:|---:|\n";
  for (const auto& c : pairs)
    md << "| " << c.baseline << " | " << c.common_seeds << " | " << c.reference_wins << " | " << c.baseline_wins << " | "
       << fmt("%+.1f pp", 100 * c.sr_difference) << " | " << fmt("%.3g", c.mcnemar_p) << " |\n";
}

json table_json(const std::vector<PolicyRow>& rows, const std::vector<PairedComparison>& pairs) {
  json j{{"policies", json::array()}, {"paired", json::array()}};
  for (const auto& r : rows)
    j["policies"].push_back({{"policy", r.policy}, {"episodes", r.episodes}, {"success", r.success}, {"drop", r.drop},
                             {"fail", r.fail}, {"invalid", r.invalid}, {"not_completed", r.not_completed},
                             {"sr", r.sr}, {"sr_ci", {r.sr_ci.low, r.sr_ci.high}}, {"ece", r.ece},
                             {"auc", std::isnan(r.auc) ? json(nullptr) : json(r.auc)}, {"executed", r.executed}, {"mean_times", r.mean_times},
                             {"view_selection_share", r.view_selection_share}, {"grasp_models", r.grasp_models}});
  for (const auto& c : pairs)
    j["paired"].push_back({{"baseline", c.baseline}, {"common_seeds", c.common_seeds}, {"reference_wins", c.reference_wins},
                           {"baseline_wins", c.baseline_wins}, {"sr_difference", c.sr_difference},
                           {"mcnemar_p", c.mcnemar_p}});
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  agdds::cli::App app{"Tables and plots of benchmark episodes (JSON Lines from the orchestrator's --results)"};
  std::vector<std::string> inputs;
  std::string out_dir = "out/benchmark", reference = "activegrasp";
  app.add_option("inputs", inputs, "files or folders of *.jsonl (shards merge)")->required();
  app.add_option("--out-dir", out_dir, "where results.md, results.json and the plots go");
  app.add_option("--reference", reference, "the policy every other one is compared with on the same seeds");
  std::string seeds;
  app.add_option("--seeds", seeds, "FIRST:END: only the lines of seeds FIRST to END - 1 (every table and plot)");
  AGDDS_CLI_PARSE(app, argc, argv);
  try {
    std::vector<EpisodeLine> lines = read_lines(inputs);
    if (lines.empty()) throw std::runtime_error("no episode lines in the inputs");
    std::string seed_note;
    if (!seeds.empty()) {
      unsigned long first = 0, end = 0;
      char tail = 0;
      if (std::sscanf(seeds.c_str(), "%lu:%lu%c", &first, &end, &tail) != 2 || first >= end || end > 0xffffffffUL)
        throw std::runtime_error("--seeds wants FIRST:END with FIRST < END, got '" + seeds + "'");
      const std::size_t all = lines.size();
      lines = lines_in_seed_range(lines, static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(end));
      if (lines.empty()) throw std::runtime_error("no episode lines of seeds " + seeds);
      seed_note = "Seeds " + std::to_string(first) + " to " + std::to_string(end - 1) + " only (`--seeds " + seeds +
                  "`): " + std::to_string(lines.size()) + " of " + std::to_string(all) + " lines.\n\n";
    }
    fs::create_directories(out_dir);
    const auto rows = policy_table(lines);
    const auto pairs = paired_comparisons(lines, reference);

    std::ofstream md(fs::path(out_dir) / "results.md");
    md << "# Benchmark results\n\n" << lines.size() << " episode lines from " << inputs.size() << " input(s).\n\n"
       << seed_note;
    json j = table_json(rows, pairs);
    if (!seeds.empty()) j["seeds"] = seeds;
    write_policy_table(md, rows);
    // Which weights each policy's grasps came from: a comparison across models is not a
    // comparison of view policies.
    std::set<std::string> all_models;
    md << "\nGrasp model (training-set hash) per policy:";
    for (const auto& r : rows) {
      std::string names;
      for (const auto& m : r.grasp_models) {
        names += (names.empty() ? "" : ", ") + (m.empty() ? std::string("not recorded") : m);
        all_models.insert(m);
      }
      md << (&r == &rows.front() ? " " : "; ") << r.policy << " " << (names.empty() ? "-" : names);
    }
    md << ".\n";
    if (all_models.size() > 1)
      md << "\n**These episodes ran with " << all_models.size()
         << " grasp models (or some lines do not name theirs): read the comparisons with that in mind.**\n";
    write_paired_table(md, pairs, reference, "Paired against " + reference + " (same seeds)");

    // Seeds whose pile is also a grasp-dataset scene the model may have trained on: the same
    // tables over the other seeds, so that the figures on unseen piles stand on their own.
    std::map<std::uint32_t, std::string> seen;  // seed -> split
    std::string held_summary;
    std::vector<PolicyRow> held_rows;  // empty unless some seeds are training piles and some are not
    for (const auto& l : lines)
      if (may_be_trained_on(l)) seen[l.seed] = dataset_split(l);
    if (!seen.empty()) {
      std::string list;
      for (const auto& [seed, split] : seen) list += (list.empty() ? "" : ", ") + std::to_string(seed) + " (" + split + ")";
      const auto held = held_out_lines(lines);
      md << "\n## Held-out piles only\n\n**" << seen.size() << " seed" << (seen.size() == 1 ? "" : "s") << " ("
         << list << ") " << (seen.size() == 1 ? "makes" : "make") << " the same pile as a grasp-dataset scene of its train or validation split** (same seed, kind and "
         << "object count): a model trained on the dataset may have seen that pile and its labels. The tables over the "
         << "other seeds:\n\n";
      json dataset_scenes = json::array();
      for (const auto& [seed, split] : seen) dataset_scenes.push_back({{"seed", seed}, {"split", split}});
      j["dataset_scenes"] = dataset_scenes;
      if (held.empty()) {
        md << "(no episode on another seed)\n";
      } else {
        held_rows = policy_table(held);
        const auto held_pairs = paired_comparisons(held, reference);
        write_policy_table(md, held_rows);
        write_paired_table(md, held_pairs, reference, "Held-out piles, paired against " + reference);
        j["held_out"] = table_json(held_rows, held_pairs);
        held_summary = "  held-out piles only (" + std::to_string(seen.size()) + " seeds are dataset train/validation scenes):\n";
        for (const auto& r : held_rows)
          held_summary += "    " + r.policy + ": " + std::to_string(r.success) + "/" + std::to_string(r.episodes) + " = " +
                          fmt("%.1f %%", 100 * r.sr) + "\n";
      }
    }
    md << "\n## Mean time per module (s, completed episodes)\n\n| policy | scene | camera moves | mapping | inference | "
          "view selection | execution | total | arm motion (simulated) |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const auto& r : rows) {
      auto t = [&](const char* k) { return fmt("%.1f", r.mean_times.count(k) ? r.mean_times.at(k) : 0.0); };
      md << "| " << r.policy << " | " << t("scene_reset_s") << " | " << t("camera_moves_s") << " | " << t("mapping_s") << " | "
         << t("inference_s") << " | " << t("view_selection_s") << " | " << t("execution_s") << " | " << t("total_s") << " | "
         << t("arm_motion_sim_s") << " |\n";
    }
    md << "\n![SR" << (held_rows.empty() ? "" : " (every seed / held-out piles)") << "](sr.png)\n\n![times](times.png)\n";
    plot_sr(rows, held_rows, (fs::path(out_dir) / "sr.png").string());
    plot_times(rows, (fs::path(out_dir) / "times.png").string());
    for (const auto& r : rows)
      if (r.policy == reference && r.executed > 0) {
        const auto cal = agdds::grasp_eval::calibrate(r.executed_p, r.executed_success, 10);
        agdds::image_io::write_png((fs::path(out_dir) / "reliability.png").string(),
                                   agdds::grasp_eval::draw_reliability_diagram(cal, reference + ": executed grasps"));
        md << "\n![reliability of " << reference << "](reliability.png)\n";
      }
    std::ofstream(fs::path(out_dir) / "results.json") << j.dump(2) << "\n";
    std::printf("%zu episode lines, %zu policies -> %s/results.md\n", lines.size(), rows.size(), out_dir.c_str());
    for (const auto& r : rows)
      std::printf("  %-24s %4d episodes  SR %5.1f %%  ECE %.3f  (S %d / D %d / F %d / I %d / not completed %d)\n",
                  r.policy.c_str(), r.episodes, 100 * r.sr, r.ece, r.success, r.drop, r.fail, r.invalid, r.not_completed);
    std::printf("%s", held_summary.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_benchmark_report: %s\n", e.what());
    return 1;
  }
}
