#include "agdds/mcap/recording_files.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <set>
#include <system_error>

#include "agdds/mcap/records.hpp"

namespace agdds::mcap {
namespace fs = std::filesystem;

std::vector<std::string> recording_files(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<std::string> in_dir;
      for (const auto& e : fs::directory_iterator(p, ec))
        if (e.is_regular_file() && e.path().extension() == ".mcap") in_dir.push_back(e.path().string());
      if (ec) throw McapError("cannot list directory " + p + ": " + ec.message());
      if (in_dir.empty()) throw McapError("directory " + p + " holds no .mcap file");
      std::sort(in_dir.begin(), in_dir.end());
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else if (fs::exists(p, ec)) {
      files.push_back(p);
    } else {
      throw McapError("no such file or directory: " + p);
    }
  }
  std::set<std::string> seen;
  for (const std::string& f : files) {
    std::error_code ec;
    const std::string key = fs::weakly_canonical(f, ec).string();
    if (!seen.insert(ec ? f : key).second) throw McapError("file " + f + " is named twice");
  }
  return files;
}

std::string split_part_path(const std::string& output_path, uint32_t index) {
  fs::path p(output_path);
  const std::string stem = p.extension() == ".mcap" ? p.stem().string() : p.filename().string();
  char suffix[32];
  std::snprintf(suffix, sizeof(suffix), "_%04u.mcap", index);
  return (p.parent_path() / (stem + suffix)).string();
}

}  // namespace agdds::mcap
