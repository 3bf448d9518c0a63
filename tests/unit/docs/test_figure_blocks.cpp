// The figure blocks of docs/ (<!-- figures:NAME --> ... <!-- /figures:NAME -->) are written by
// tools/update-figures.sh: every block in docs/ is registered there and every registered block
// exists in its file, each says when, on which commit and machine (speed probe) it was measured,
// and the script really rewrites a block (a quick run on a copy of docs/splatting.md) without
// touching the text around it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = AGDDS_SOURCE_DIR;

std::string read(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

int run(const std::string& cmd, std::string* out) {
  const fs::path log = fs::temp_directory_path() / ("agdds_figures_" + std::to_string(::getpid()) + ".txt");
  const int rc = std::system((cmd + " > '" + log.string() + "' 2>&1").c_str());
  *out = read(log);
  fs::remove(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

struct Block {
  std::string file;                // relative to the root
  std::vector<std::string> lines;  // between the markers
};

// Every block of every docs/*.md; a begin without its end, a nested or a repeated name fails.
std::map<std::string, Block> blocks_in_docs() {
  std::map<std::string, Block> blocks;
  const std::regex begin(R"(^<!-- figures:([a-z0-9-]+) -->$)"), end(R"(^<!-- /figures:([a-z0-9-]+) -->$)");
  for (const auto& e : fs::directory_iterator(kRoot / "docs")) {
    if (e.path().extension() != ".md") continue;
    const std::string file = "docs/" + e.path().filename().string();
    std::string open;
    for (const std::string& l : lines_of(read(e.path()))) {
      std::smatch m;
      if (std::regex_match(l, m, begin)) {
        EXPECT_TRUE(open.empty()) << file << ": block " << m[1] << " starts inside block " << open;
        EXPECT_FALSE(blocks.count(m[1])) << file << ": a second block named " << m[1];
        open = m[1];
        blocks[open].file = file;
      } else if (std::regex_match(l, m, end)) {
        EXPECT_EQ(m[1].str(), open) << file << ": end marker of " << m[1] << " without its begin";
        open.clear();
      } else if (!open.empty()) {
        blocks[open].lines.push_back(l);
      } else {
        EXPECT_EQ(l.find("figures:"), std::string::npos) << file << ": a marker that is not on its own line: " << l;
      }
    }
    EXPECT_TRUE(open.empty()) << file << ": block " << open << " has no end marker";
  }
  return blocks;
}

TEST(FigureBlocks, EveryBlockIsRegisteredAndSaysWhenWhereAndOnWhichMachine) {
  std::string out;
  ASSERT_EQ(run("bash '" + (kRoot / "tools" / "update-figures.sh").string() + "' --list", &out), 0) << out;
  std::map<std::string, std::string> registered;  // name -> file
  for (const std::string& l : lines_of(out)) {
    const auto tab = l.find('\t');
    ASSERT_NE(tab, std::string::npos) << l;
    registered[l.substr(0, tab)] = l.substr(tab + 1, l.find('\t', tab + 1) - tab - 1);
  }
  ASSERT_GE(registered.size(), 5u) << out;
  const std::map<std::string, Block> blocks = blocks_in_docs();
  for (const auto& [name, file] : registered) {
    auto it = blocks.find(name);
    ASSERT_NE(it, blocks.end()) << "registered block " << name << " is not in " << file;
    EXPECT_EQ(it->second.file, file) << name;
  }
  const std::regex measured(R"(^Measured \d{4}-\d{2}-\d{2} \d{2}:\d{2} UTC, commit [0-9a-f]{7,}.*, with `.+`\.$)");
  const std::regex machine(R"(^machine: .+, \d+ cores \| speed [0-9.]+x .*\| 2 threads [0-9.]+x .*$)");
  for (const auto& [name, b] : blocks) {
    EXPECT_TRUE(registered.count(name)) << b.file << ": block " << name << " is not registered in tools/update-figures.sh";
    ASSERT_GE(b.lines.size(), 4u) << name;
    EXPECT_TRUE(std::regex_match(b.lines[0], measured)) << name << ": " << b.lines[0];
    EXPECT_TRUE(std::regex_match(b.lines[1], machine)) << name << ": " << b.lines[1];
    EXPECT_EQ(b.lines[0].find("QUICK"), std::string::npos) << name << ": quick smoke figures were committed";
    bool table_or_text = false;
    for (const std::string& l : b.lines) table_or_text |= l.rfind("|", 0) == 0 || l == "```text";
    EXPECT_TRUE(table_or_text) << name << ": no table and no tool output";
  }
}

TEST(FigureBlocks, TheScriptRewritesABlockAndLeavesTheTextAroundIt) {
  const fs::path dir = fs::temp_directory_path() / ("agdds_figures_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "docs");
  fs::copy_file(kRoot / "docs" / "splatting.md", dir / "docs" / "splatting.md");
  const std::vector<std::string> before = lines_of(read(dir / "docs" / "splatting.md"));

  std::string out;
  const std::string script = "bash '" + (kRoot / "tools" / "update-figures.sh").string() + "'";
  const std::string env = "BUILD_DIR='" + std::string(AGDDS_BUILD_DIR) + "' ";
  ASSERT_EQ(run(env + script + " --quick --only splat-speed --docs '" + dir.string() + "'", &out), 0) << out;
  const std::vector<std::string> after = lines_of(read(dir / "docs" / "splatting.md"));

  auto block_range = [](const std::vector<std::string>& l) {
    size_t b = 0, e = 0;
    for (size_t i = 0; i < l.size(); ++i) {
      if (l[i] == "<!-- figures:splat-speed -->") b = i;
      if (l[i] == "<!-- /figures:splat-speed -->") e = i;
    }
    return std::make_pair(b, e);
  };
  const auto [b0, e0] = block_range(before);
  const auto [b1, e1] = block_range(after);
  ASSERT_LT(b1, e1);
  EXPECT_EQ(std::vector<std::string>(before.begin(), before.begin() + b0 + 1),
            std::vector<std::string>(after.begin(), after.begin() + b1 + 1)) << "text before the block changed";
  EXPECT_EQ(std::vector<std::string>(before.begin() + e0, before.end()), std::vector<std::string>(after.begin() + e1, after.end()))
      << "text after the block changed";

  char today[16];
  const std::time_t now = std::time(nullptr);
  std::strftime(today, sizeof(today), "%Y-%m-%d", std::gmtime(&now));
  EXPECT_EQ(after[b1 + 1].rfind(std::string("Measured ") + today, 0), 0u) << after[b1 + 1];
  EXPECT_NE(after[b1 + 1].find("QUICK"), std::string::npos);
  EXPECT_EQ(after[b1 + 2].rfind("machine: ", 0), 0u) << after[b1 + 2];
  bool row = false;
  for (size_t i = b1; i < e1; ++i) row |= after[i].rfind("| 160x160 | 20000 |", 0) == 0;
  EXPECT_TRUE(row) << "the quick run's table row is in the block:\n" << read(dir / "docs" / "splatting.md");

  EXPECT_EQ(run(script + " --only no-such-block", &out), 2) << out;
  EXPECT_NE(out.find("no figure block named 'no-such-block'"), std::string::npos) << out;
  fs::remove_all(dir);
}

}  // namespace
