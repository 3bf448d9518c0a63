#pragma once
// A recording given as several MCAP files or a directory of them (the parts of a split
// recording: run_0000.mcap, run_0001.mcap, ...), and the names the recorder gives those parts.

#include <cstdint>
#include <string>
#include <vector>

namespace agdds::mcap {

/// The files of a recording: each argument is a file (kept in the given order) or a directory,
/// which stands for its *.mcap files sorted by name. Throws McapError when an argument does not
/// exist or a directory holds no .mcap file, or when the same file is named twice.
std::vector<std::string> recording_files(const std::vector<std::string>& paths);

/// The name of part `index` of a split recording written to `output_path`: "dir/run.mcap" gives
/// "dir/run_0000.mcap", "dir/run_0001.mcap", ... (the extension ".mcap" is kept or added).
std::string split_part_path(const std::string& output_path, uint32_t index);

}  // namespace agdds::mcap
