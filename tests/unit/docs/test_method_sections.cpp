// Comments in the code say "method.md section 6" or "method.md sections 1-2": each named section
// must exist in docs/method.md (a heading "## N. ..."), and no comment may point at files outside
// the repository (../shared, platform-notes), which a user who clones it cannot follow.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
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

// Sources, build files and contracts of the repository (not build trees, not docs/method.md itself).
std::vector<fs::path> code_files() {
  static const std::set<std::string> kExt{".cpp", ".hpp", ".h", ".in", ".idl", ".xml", ".txt", ".cmake", ".sh", ".yaml", ".md"};
  std::vector<fs::path> out;
  for (const char* top : {"common", "services", "tools", "tests", "idl", "deploy", "cmake", "docs"}) {
    if (!fs::exists(kRoot / top)) continue;
    for (auto it = fs::recursive_directory_iterator(kRoot / top); it != fs::recursive_directory_iterator(); ++it) {
      const fs::directory_entry& e = *it;
      if (e.is_directory() && e.path().filename() == "node_modules") {  // npm packages of tests/foxglove: not ours
        it.disable_recursion_pending();
        continue;
      }
      if (!e.is_regular_file() || !kExt.count(e.path().extension().string())) continue;
      if (e.path() == kRoot / "docs" / "method.md" || e.path().filename() == "test_method_sections.cpp") continue;
      out.push_back(e.path());
    }
  }
  out.push_back(kRoot / "README.md");
  out.push_back(kRoot / "CMakeLists.txt");
  return out;
}

std::set<int> method_sections() {
  std::set<int> s;
  const std::string text = read(kRoot / "docs" / "method.md");
  const std::regex heading(R"((^|\n)## (\d+)\.)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), heading); it != std::sregex_iterator(); ++it)
    s.insert(std::stoi((*it)[2]));
  return s;
}

TEST(MethodSections, DocsMethodMdHasTheSectionsTheCodeNames) {
  const std::set<int> sections = method_sections();
  ASSERT_FALSE(sections.empty()) << "docs/method.md has no '## N.' headings";
  // "method.md section 6", "method.md sections 1-2", "method.md sections 1 and 2"
  const std::regex ref(R"(method\.md,? sections? (\d+)(?:\s*(?:-|and|,)\s*(\d+))?)");
  int refs = 0;
  for (const fs::path& p : code_files()) {
    const std::string text = read(p);
    for (auto it = std::sregex_iterator(text.begin(), text.end(), ref); it != std::sregex_iterator(); ++it) {
      ++refs;
      const int first = std::stoi((*it)[1]);
      const int last = (*it)[2].matched ? std::stoi((*it)[2]) : first;
      for (int n = first; n <= last; ++n)
        EXPECT_TRUE(sections.count(n)) << fs::relative(p, kRoot).string() << ": '" << it->str()
                                       << "' names section " << n << ", which docs/method.md does not have";
    }
  }
  EXPECT_GT(refs, 0) << "the scan found no references at all: is the pattern still right?";
}

TEST(MethodSections, NoCommentPointsOutsideTheRepository) {
  for (const fs::path& p : code_files()) {
    const std::string text = read(p);
    for (const char* outside : {"platform-notes", "../shared", "shared/reference"})
      EXPECT_EQ(text.find(outside), std::string::npos)
          << fs::relative(p, kRoot).string() << " points at '" << outside << "', which is not in the repository";
  }
}

}  // namespace
