// agdds_mcap_info FILE...: duration, start/end, message count and per-topic type, count, rate and
// size of MCAP recordings (like `ros2 bag info`). Files without a summary (a killed recorder)
// are scanned up to their last complete chunk, and say so. Exit code 1 on unreadable files.

#include <cstdio>
#include <cstring>

#include "recording_summary.hpp"

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fprintf(stderr, "usage: agdds_mcap_info FILE.mcap [FILE.mcap ...]\n");
    return argc < 2 ? 2 : 0;
  }
  int rc = 0;
  for (int i = 1; i < argc; ++i) {
    try {
      agdds::mcap::Reader reader(argv[i]);
      std::fputs(agdds::mcap_info::format_summary(agdds::mcap_info::summarize(reader, argv[i])).c_str(), stdout);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "agdds_mcap_info: %s: %s\n", argv[i], e.what());
      rc = 1;
    }
    if (i + 1 < argc) std::fputs("\n", stdout);
  }
  return rc;
}
