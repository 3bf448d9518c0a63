#pragma once
// The episode report: report.json (everything the record holds) and report.md (tables and the
// pictures of episode_pictures.hpp) in the episode's folder, and the one-line JSON summary that
// episodes.jsonl and the benchmark collect.

#include <nlohmann/json.hpp>
#include <string>

#include "episode_runner.hpp"

namespace agdds::orchestrator {

/// Writes report.json and report.md into record.options.out_dir (nothing when it is empty).
void write_report(const EpisodeRecord& record);

/// One line per episode: id, method, scene, completed / failure, outcome, p_S executed, views,
/// entropy, module times.
nlohmann::json summary_line(const EpisodeRecord& record);

}  // namespace agdds::orchestrator
