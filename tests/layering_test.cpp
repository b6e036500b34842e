// The dependency rule of docs/architecture.md, enforced: the allowed-include table is read from
// that document (so the rule and its description cannot drift) and every project include in
// src/**/*.{h,hpp,c,cpp} is checked against it. A wrong-way include, a folder without a row or
// a row naming an unknown folder fails with the file, line and include; so does a row that lists a
// folder its files do not include (the table states direct dependencies, not closures).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "support/paths.hpp"

namespace rc {
namespace {

namespace fs = std::filesystem;

// folder -> what it may include: folder names ("core") and single headers ("core/rng.hpp").
using Table = std::map<std::string, std::set<std::string>>;

// Rows "| `src/F` | holds | `a` `b` ... |" of the table; the last cell's backticked words.
Table parse_table(const std::string& markdown) {
  Table table;
  std::istringstream in(markdown);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| `src/", 0) != 0) continue;
    const size_t name_end = line.find('`', 7);
    const std::string folder = line.substr(7, name_end - 7);
    const std::string last_cell = line.substr(line.rfind('|', line.size() - 2));
    std::set<std::string> allowed;
    for (size_t p = last_cell.find('`'); p != std::string::npos; p = last_cell.find('`', p)) {
      const size_t q = last_cell.find('`', p + 1);
      allowed.insert(last_cell.substr(p + 1, q - p - 1));
      p = q + 1;
    }
    table[folder] = allowed;
  }
  return table;
}

struct Include {
  std::string file;   // path relative to src/, e.g. "eval/report.cpp"
  int line = 0;
  std::string target; // "train/trainer.hpp"
};

// Every violation of `table` among `includes`, one line each.
std::vector<std::string> violations(const Table& table, const std::vector<Include>& includes) {
  std::vector<std::string> out;
  for (const Include& inc : includes) {
    const std::string from = inc.file.substr(0, inc.file.find('/'));
    const std::string where = "src/" + inc.file + ":" + std::to_string(inc.line) + ": ";
    const auto row = table.find(from);
    if (row == table.end()) {
      out.push_back(where + "folder src/" + from + " has no row in docs/architecture.md");
      continue;
    }
    const size_t slash = inc.target.find('/');
    if (slash == std::string::npos) {
      out.push_back(where + "#include \"" + inc.target + "\" does not name its folder");
      continue;
    }
    const std::string to = inc.target.substr(0, slash);
    if (to == from || row->second.count(to) || row->second.count(inc.target)) continue;
    out.push_back(where + "#include \"" + inc.target + "\": src/" + from + " may not include src/" + to +
                  " (docs/architecture.md)");
  }
  return out;
}

std::vector<Include> scan(const fs::path& src) {
  std::vector<Include> out;
  for (const auto& e : fs::recursive_directory_iterator(src)) {
    const std::string ext = e.path().extension().string();
    if (!e.is_regular_file() || (ext != ".h" && ext != ".hpp" && ext != ".c" && ext != ".cpp")) continue;
    std::ifstream in(e.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      size_t p = line.find_first_not_of(" \t");
      if (p == std::string::npos || line.compare(p, 8, "#include") != 0) continue;
      const size_t open = line.find('"', p);
      if (open == std::string::npos) continue;   // <standard header>
      const size_t close = line.find('"', open + 1);
      out.push_back({fs::relative(e.path(), src).generic_string(), n, line.substr(open + 1, close - open - 1)});
    }
  }
  return out;
}

std::string read_doc() {
  const std::string path = testing::source_dir() + "/docs/architecture.md";
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(Layering, EveryIncludeInSrcFollowsTheTable) {
  const fs::path src = fs::path(testing::source_dir()) / "src";
  ASSERT_TRUE(fs::is_directory(src)) << src << " not found (set RESCHUNK_SOURCE)";
  const Table table = parse_table(read_doc());
  ASSERT_GE(table.size(), 10u) << "docs/architecture.md: the folder table was not found";
  // Every folder of src/ has a row, and every row and permission names a folder that exists.
  for (const auto& e : fs::directory_iterator(src)) {
    if (!e.is_directory()) continue;
    const std::string folder = e.path().filename().string();
    EXPECT_TRUE(table.count(folder)) << "src/" << folder << " has no row in docs/architecture.md";
  }
  for (const auto& [folder, allowed] : table) {
    for (const std::string& a : allowed) {
      const std::string to = a.substr(0, a.find('/'));
      EXPECT_TRUE(table.count(to)) << "row src/" << folder << " allows unknown '" << a << "'";
    }
  }
  const std::vector<Include> includes = scan(src);
  ASSERT_GT(includes.size(), 100u);
  for (const std::string& v : violations(table, includes)) ADD_FAILURE() << v;
}

// The rows list direct dependencies: each allowed folder or header is included by at least one
// file of the row's folder (a closure would allow more than the code uses).
std::vector<std::string> unused_permissions(const Table& table, const std::vector<Include>& includes) {
  std::set<std::pair<std::string, std::string>> used;  // (from folder, to folder) and (from, header)
  for (const Include& inc : includes) {
    const std::string from = inc.file.substr(0, inc.file.find('/'));
    used.insert({from, inc.target.substr(0, inc.target.find('/'))});
    used.insert({from, inc.target});
  }
  std::vector<std::string> out;
  for (const auto& [folder, allowed] : table)
    for (const std::string& a : allowed)
      if (!used.count({folder, a}))
        out.push_back("row src/" + folder + " of docs/architecture.md allows '" + a + "', which no file of src/" + folder +
                      " includes (list direct dependencies only)");
  return out;
}

TEST(Layering, EveryRowListsOnlyDirectDependencies) {
  const fs::path src = fs::path(testing::source_dir()) / "src";
  ASSERT_TRUE(fs::is_directory(src)) << src << " not found (set RESCHUNK_SOURCE)";
  const Table table = parse_table(read_doc());
  ASSERT_GE(table.size(), 10u);
  for (const std::string& v : unused_permissions(table, scan(src))) ADD_FAILURE() << v;
  // The check itself: a permission nobody uses is reported, a used one is not.
  const Table t = {{"eval", {"core", "io"}}};
  const std::vector<std::string> u = unused_permissions(t, {{"eval/report.cpp", 3, "core/error.hpp"}});
  ASSERT_EQ(u.size(), 1u);
  EXPECT_NE(u[0].find("allows 'io'"), std::string::npos) << u[0];
}

TEST(Layering, TheCheckCatchesWrongWayIncludes) {
  const Table table = parse_table(read_doc());
  ASSERT_TRUE(table.count("eval") && table.count("io") && table.count("infer"));
  const std::vector<Include> bad = {
      {"eval/predictor_factory.cpp", 7, "train/checkpoint_predictor.hpp"},  // inference on training
      {"model/reschunk.hpp", 19, "io/tns.hpp"},                             // model on a file format
      {"nn/linear.cpp", 3, "kernels/gemm.hpp"},                             // allowed: kernels
      {"infer/forward.cpp", 4, "core/tensor.hpp"},                          // infer: no core header
      {"io/tns.cpp", 2, "io/tns.hpp"},                                      // own folder
      {"newfolder/x.cpp", 1, "core/error.hpp"},                             // no row
      {"app/main.cpp", 3, "commands.hpp"},                                  // no folder
  };
  const std::vector<std::string> v = violations(table, bad);
  ASSERT_EQ(v.size(), 5u);
  EXPECT_NE(v[0].find("src/eval/predictor_factory.cpp:7: #include \"train/checkpoint_predictor.hpp\""), std::string::npos) << v[0];
  EXPECT_NE(v[1].find("src/model may not include src/io"), std::string::npos) << v[1];
  EXPECT_NE(v[2].find("src/infer may not include src/core"), std::string::npos) << v[2];
  EXPECT_NE(v[3].find("has no row"), std::string::npos) << v[3];
  EXPECT_NE(v[4].find("does not name its folder"), std::string::npos) << v[4];
}

}  // namespace
}  // namespace rc
