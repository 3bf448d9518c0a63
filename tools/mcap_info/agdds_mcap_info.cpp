// agdds_mcap_info FILE|DIR...: duration, start/end, message count and per-topic type, count, rate
// and size of a recording (like `ros2 bag info`). Several files, or a directory (its *.mcap by
// name), are one recording: the parts of a split recording. Files without a summary (a killed
// recorder) are scanned up to their last complete chunk, and say so.
//
//   agdds_mcap_info run_0000.mcap run_0001.mcap     one summary over both parts
//   agdds_mcap_info --separate a.mcap b.mcap         one summary per file
//   agdds_mcap_info run/ --export out/ [--include 'ag/camera/*']
//       RgbdFrame messages to PNG (colour, depth colour map, depth in mm as 16-bit PNG, mask) and
//       one nerfstudio transforms.json over them, GaussianMap messages to .ply
//   agdds_mcap_info run/ --foxglove episode_foxglove.mcap
//       the recording in Foxglove's well-known schemas (images, camera transforms and
//       calibration, map point clouds, grasp arrows): open the file in Foxglove
//
// Exit code 1 on unreadable files or a failed export, 2 on bad arguments.

#include <cstdio>
#include <filesystem>
#include <system_error>

#include "agdds/cli/cli.hpp"

#include "agdds/mcap/recording_files.hpp"
#include "foxglove_export.hpp"
#include "recording_export.hpp"
#include "recording_summary.hpp"

namespace agdds {
namespace {

int run(int argc, char** argv) {
  agdds::cli::App app("Summarise an MCAP recording and export its images (PNG), depth (16-bit PNG in mm), cameras "
               "(nerfstudio transforms.json) and maps (3DGS .ply)");
  std::vector<std::string> inputs, include, exclude;
  std::string export_dir, foxglove_file, foxglove_compression = "zstd";
  bool separate = false;
  app.add_option("files", inputs, "MCAP files or directories of one recording")->required();
  app.add_flag("--separate", separate, "summarise each file on its own instead of as one recording");
  app.add_option(
      "--export", export_dir,
      "write into DIR (created if missing): per RgbdFrame the colour, a depth colour map, the depth in mm "
      "(16-bit PNG, 0 = none) and the mask as PNG, one transforms.json (nerfstudio) over the frames, and "
      "GaussianMap messages as .ply");
  agdds::cli::Option* foxglove_option = app.add_option(
      "--foxglove", foxglove_file,
      "write FILE: the recording converted to Foxglove's well-known schemas (JSON): per RgbdFrame topic T "
      "T/rgb, T/depth (32FC1 m), T/mask (RawImage), T/calibration and /tf (world -> camera); per map topic "
      "T/means (PointCloud coloured by colour, with target_probability and opacity); grasp sets and the "
      "executed grasp as SceneUpdate arrows coloured by p_S");
  app.add_option("--foxglove-compression", foxglove_compression, "with --foxglove: chunk compression none|zstd|lz4")
      ->needs(foxglove_option)
      ->check(agdds::cli::IsMember({"none", "zstd", "lz4"}));
  // A filter without --export or --foxglove would silently do nothing: refused below (exit 2).
  agdds::cli::Option* include_option =
      app.add_option("--include", include, "with --export/--foxglove: glob of topics to convert (repeatable; default: all)");
  agdds::cli::Option* exclude_option =
      app.add_option("--exclude", exclude, "with --export/--foxglove: glob of topics not to convert (repeatable)");
  if (const auto code = app.parse(argc, argv)) return *code == 0 ? 0 : 2;  // --help is 0; every usage error is 2
  if ((include_option->count() || exclude_option->count()) && export_dir.empty() && foxglove_file.empty()) {
    std::fprintf(stderr, "agdds_mcap_info: --include/--exclude select topics for --export or --foxglove; give one of them\n");
    return 2;
  }

  std::vector<std::string> files;
  try {
    files = mcap::recording_files(inputs);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_mcap_info: %s\n", e.what());
    return 2;
  }
  int rc = 0;
  std::vector<mcap_info::RecordingSummary> parts;
  for (const std::string& f : files) {
    try {
      const mcap::Reader reader(f);
      parts.push_back(mcap_info::summarize(reader, f));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "agdds_mcap_info: %s: %s\n", f.c_str(), e.what());
      rc = 1;
    }
  }
  if (separate) {
    for (size_t i = 0; i < parts.size(); ++i)
      std::printf("%s%s", i ? "\n" : "", mcap_info::format_summary(parts[i]).c_str());
  } else if (!parts.empty()) {
    std::fputs(mcap_info::format_summary(mcap_info::merge(parts)).c_str(), stdout);
  }
  if (!export_dir.empty()) {
    if (rc != 0) {
      std::fprintf(stderr, "agdds_mcap_info: not exporting: a file of the recording is unreadable\n");
      return rc;
    }
    std::error_code ec;
    std::filesystem::create_directories(export_dir, ec);
    if (ec || !std::filesystem::is_directory(export_dir)) {
      std::fprintf(stderr, "agdds_mcap_info: cannot create the export folder %s: %s\n", export_dir.c_str(),
                   ec ? ec.message().c_str() : "a file of that name exists");
      return 1;
    }
    try {
      const mcap_info::ExportResult r = mcap_info::export_recording(files, {export_dir, include, exclude});
      for (const std::string& why : r.skipped) std::fprintf(stderr, "agdds_mcap_info: skipped %s\n", why.c_str());
      std::printf("Export:            %llu frames (4 PNGs each), %llu maps (.ply), %zu skipped, into %s\n",
                  static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.maps), r.skipped.size(),
                  export_dir.c_str());
      if (!r.transforms_file.empty())
        std::printf("Cameras:           %s (nerfstudio layout, %llu frames of %zu episode%s)\n", r.transforms_file.c_str(),
                    static_cast<unsigned long long>(r.frames), r.episodes.size(), r.episodes.size() == 1 ? "" : "s");
      if (r.episodes.size() > 1)
        std::fprintf(stderr, "agdds_mcap_info: note: transforms.json holds frames of %zu episodes (different scenes); "
                     "each frame names its episode_id\n", r.episodes.size());
      if (!r.skipped.empty()) rc = 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "agdds_mcap_info: export failed: %s\n", e.what());
      return 1;
    }
  }
  if (!foxglove_file.empty()) {
    if (rc != 0) {
      std::fprintf(stderr, "agdds_mcap_info: not converting: a file of the recording is unreadable\n");
      return rc;
    }
    const std::filesystem::path parent = std::filesystem::path(foxglove_file).parent_path();
    if (!parent.empty() && !std::filesystem::is_directory(parent)) {
      std::fprintf(stderr, "agdds_mcap_info: the folder of --foxglove %s does not exist\n", foxglove_file.c_str());
      return 1;
    }
    try {
      const mcap_info::FoxgloveResult r = mcap_info::export_foxglove(
          files, {foxglove_file, include, exclude, mcap::parse_compression(foxglove_compression)});
      for (const std::string& why : r.skipped) std::fprintf(stderr, "agdds_mcap_info: skipped %s\n", why.c_str());
      std::printf("Foxglove:          %s: %llu frames, %llu maps, %llu grasp sets, %llu grasp outcomes -> %llu messages "
                  "on %zu topics, %zu skipped\n",
                  foxglove_file.c_str(), static_cast<unsigned long long>(r.frames), static_cast<unsigned long long>(r.maps),
                  static_cast<unsigned long long>(r.grasp_sets), static_cast<unsigned long long>(r.outcomes),
                  static_cast<unsigned long long>(r.messages), r.topics.size(), r.skipped.size());
      if (!r.skipped.empty()) rc = 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "agdds_mcap_info: Foxglove conversion failed: %s\n", e.what());
      return 1;
    }
  }
  return rc;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) { return agdds::run(argc, argv); }
