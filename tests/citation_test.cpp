// Every Markdown file the code cites is part of the repository: each `NAME.md` word in a comment
// or string of src/ and tests/ (C, C++, Python and shell files) must name a file relative to the
// repository root (docs/protocols.md, README.md, ...). A citation of a document a reader of the
// repository cannot open fails with the file, line and the word. (This file's own examples are
// not scanned.)
#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/paths.hpp"

namespace rc {
namespace {

namespace fs = std::filesystem;

struct Citation {
  std::string file;  // relative to the repository root
  int line = 0;
  std::string target;
};

bool path_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-' ||
         c == '.' || c == '/';
}

// The words ending in ".md" of one line: the longest run of path characters before each ".md"
// that is not followed by another word character.
std::vector<std::string> cited_in(const std::string& line) {
  std::vector<std::string> out;
  for (size_t p = line.find(".md"); p != std::string::npos; p = line.find(".md", p + 3)) {
    const size_t end = p + 3;
    if (end < line.size() && (std::isalnum(static_cast<unsigned char>(line[end])) || line[end] == '_')) continue;
    size_t begin = p;
    while (begin > 0 && path_char(line[begin - 1])) --begin;
    std::string word = line.substr(begin, end - begin);
    while (!word.empty() && (word[0] == '/' || word[0] == '.')) word.erase(0, 1);
    if (word.size() > 3) out.push_back(word);
  }
  return out;
}

bool scanned(const fs::path& p) {
  const std::string e = p.extension().string();
  return e == ".c" || e == ".h" || e == ".cpp" || e == ".hpp" || e == ".inc" || e == ".py" || e == ".sh";
}

std::vector<Citation> scan(const fs::path& root, const std::string& folder) {
  std::vector<Citation> out;
  for (const auto& e : fs::recursive_directory_iterator(root / folder)) {
    if (!e.is_regular_file() || !scanned(e.path())) continue;
    if (e.path().filename() == "citation_test.cpp") continue;  // its examples cite missing files
    std::ifstream in(e.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      for (const std::string& w : cited_in(line))
        out.push_back({fs::relative(e.path(), root).generic_string(), n, w});
    }
  }
  return out;
}

// The citations among `cites` whose target is not a file under `root`, one line each.
std::vector<std::string> dangling(const fs::path& root, const std::vector<Citation>& cites) {
  std::vector<std::string> out;
  for (const Citation& c : cites)
    if (!fs::is_regular_file(root / c.target))
      out.push_back(c.file + ":" + std::to_string(c.line) + ": cites " + c.target +
                    ", expected a file of the repository (a path from its root, e.g. docs/protocols.md)");
  return out;
}

TEST(Citations, EveryCitedMarkdownFileIsInTheRepository) {
  const fs::path root = testing::source_dir();
  ASSERT_TRUE(fs::is_directory(root / "src")) << root << "/src not found (set RESCHUNK_SOURCE)";
  size_t total = 0;
  for (const char* folder : {"src", "tests"}) {
    const std::vector<Citation> cites = scan(root, folder);
    total += cites.size();
    for (const std::string& d : dangling(root, cites)) ADD_FAILURE() << d;
  }
  EXPECT_GT(total, 100u) << "fewer citations than the code holds: the scan is broken";
}

TEST(Citations, TheCheckCatchesMissingDocuments) {
  const fs::path root = testing::source_dir();
  EXPECT_EQ(cited_in("// see protocols.md 3b and docs/skeletons.md."),
            (std::vector<std::string>{"protocols.md", "docs/skeletons.md"}));
  EXPECT_EQ(cited_in("// (docs/model.md, `README.md`) and x.mdx"), (std::vector<std::string>{"docs/model.md", "README.md"}));
  const std::vector<Citation> cites = {
      {"src/eval/protocol.cpp", 1, "protocols.md"},        // outside the repository
      {"src/motion/fk.hpp", 2, "docs/PERF.md"},            // no such document
      {"src/eval/protocol.cpp", 3, "docs/protocols.md"},   // present
      {"tests/support/paths.hpp", 4, "README.md"},         // present, at the root
  };
  const std::vector<std::string> d = dangling(root, cites);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NE(d[0].find("src/eval/protocol.cpp:1: cites protocols.md"), std::string::npos) << d[0];
  EXPECT_NE(d[1].find("src/motion/fk.hpp:2: cites docs/PERF.md"), std::string::npos) << d[1];
}

}  // namespace
}  // namespace rc
