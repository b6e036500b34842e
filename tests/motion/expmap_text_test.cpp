// Tests for src/motion/expmap_text.cpp: real H3.6M and CMU files (shapes, values compared with
// an independent istringstream parse), malformed inputs with file:line messages, lossless
// write/read, atomic write failure, downsampling.
#include "motion/expmap_text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace rc::motion {
namespace {

using rc::testing::fails_with;
using rc::testing::TempDir;

std::vector<double> parse_line_independently(const std::string& line) {
  std::vector<double> v;
  std::istringstream ss(line);
  std::string tok;
  while (std::getline(ss, tok, ',')) v.push_back(std::stod(tok));
  return v;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::vector<std::string> out;
  std::istringstream ss(rc::testing::read_all(path));
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}

// The file read as `s` has the frame count MANIFEST.txt lists, `values` numbers per frame, and
// its frames `checked` hold the numbers of their lines, parsed independently.
void expect_as_its_lines(const ExpmapSequence& s, const std::string& path, int64_t values, int64_t frames,
                         std::initializer_list<int64_t> checked) {
  EXPECT_EQ(s.values_per_frame, values);
  const std::vector<std::string> lines = lines_of(path);
  ASSERT_EQ(s.frames, frames);
  ASSERT_EQ(static_cast<int64_t>(lines.size()), frames);
  for (int64_t f : checked) {
    const std::vector<double> want = parse_line_independently(lines[static_cast<size_t>(f)]);
    ASSERT_EQ(static_cast<int64_t>(want.size()), s.values_per_frame);
    for (int64_t k = 0; k < s.values_per_frame; ++k) EXPECT_EQ(s.frame(f)[k], want[static_cast<size_t>(k)]) << f << "," << k;
  }
}

TEST(ExpmapText, RealH36mFile) {
  const std::string path = rc::testing::data_dir() + "/h36m/S5/walking_1.txt";
  RC_REQUIRE_PATH(path);
  const ExpmapSequence s = read_expmap_text(path, 99);
  expect_as_its_lines(s, path, 99, 3000, {0, 1, 1234, 2999});
  ASSERT_EQ(s.data.size(), 3000u * 99u);
  EXPECT_EQ(s.source, path);
  for (int k = 0; k < 6; ++k) EXPECT_NEAR(s.frame(0)[k], 0.0, 1e-7);  // docs/protocols.md §1.7: row 0 root = 0
  // 0 = take the first line's count.
  EXPECT_EQ(read_expmap_text(path, 0).values_per_frame, 99);
  EXPECT_TRUE(fails_with([&] { read_expmap_text(path, 117); }, {path + ":1", "found 99 values, expected 117"}));
}

TEST(ExpmapText, RealCmuFile) {
  const std::string path = rc::testing::data_dir() + "/cmu/test/walking/walking_1.txt";
  RC_REQUIRE_PATH(path);
  expect_as_its_lines(read_expmap_text(path, 117), path, 117, 359, {200});
}

TEST(ExpmapText, SmallFileExponentsAndCrlf) {
  TempDir t;
  const std::string p = t.write("a.txt", "1,2.5,-3e-2\r\n4E+1, +5 ,-0\r\n");
  const ExpmapSequence s = read_expmap_text(p, 3);
  ASSERT_EQ(s.frames, 2);
  EXPECT_EQ(s.data, (std::vector<double>{1, 2.5, -0.03, 40, 5, -0.0}));
  // Last line without a newline is fine too.
  EXPECT_EQ(read_expmap_text(t.write("b.txt", "1,2\n3,4"), 2).frames, 2);
}

TEST(ExpmapText, MalformedInputsNameFileAndLine) {
  TempDir t;
  const std::string wrong = t.write("wrong.txt", "1,2,3\n4,5,6\n7,8\n");
  EXPECT_TRUE(fails_with([&] { read_expmap_text(wrong, 3); }, {wrong + ":3", "found 2 values, expected 3"}));
  EXPECT_TRUE(fails_with([&] { read_expmap_text(wrong, 0); }, {wrong + ":3", "found 2 values, expected 3"}));
  const std::string text = t.write("text.txt", "1,2,3\n4,abc,6\n");
  EXPECT_TRUE(fails_with([&] { read_expmap_text(text, 3); }, {text + ":2", "value 2", "'abc'", "finite number"}));
  const std::string partial = t.write("partial.txt", "1,2,3x\n");
  EXPECT_TRUE(fails_with([&] { read_expmap_text(partial, 3); }, {partial + ":1", "'3x'"}));
  const std::string nan = t.write("nan.txt", "1,2,3\n1,nan,3\n");
  EXPECT_TRUE(fails_with([&] { read_expmap_text(nan, 3); }, {nan + ":2", "'nan'"}));
  const std::string inf = t.write("inf.txt", "1,2,3\n1,2,-inf\n");
  EXPECT_TRUE(fails_with([&] { read_expmap_text(inf, 3); }, {inf + ":2", "'-inf'"}));
  const std::string huge = t.write("huge.txt", "1,2,1e999\n");  // overflows double
  EXPECT_TRUE(fails_with([&] { read_expmap_text(huge, 3); }, {huge + ":1", "'1e999'"}));
  const std::string empty = t.write("empty.txt", "");
  EXPECT_TRUE(fails_with([&] { read_expmap_text(empty, 99); }, {empty, "empty file"}));
  const std::string blank = t.write("blank.txt", "\n\n");
  EXPECT_TRUE(fails_with([&] { read_expmap_text(blank, 99); }, {blank, "empty file"}));
  const std::string trailing = t.write("trailing.txt", "1,2,3\n1,2,3,\n");
  EXPECT_TRUE(fails_with([&] { read_expmap_text(trailing, 3); }, {trailing + ":2", "trailing comma"}));
  const std::string gap = t.write("gap.txt", "1,2,3\n\n1,2,3\n");
  EXPECT_TRUE(fails_with([&] { read_expmap_text(gap, 3); }, {gap + ":2", "empty line"}));
  const std::string missing = t.file("does_not_exist.txt");
  EXPECT_TRUE(fails_with([&] { read_expmap_text(missing, 3); }, {missing, "cannot open"}));
}

TEST(ExpmapText, NonFiniteKeptOnlyWhenAllowed) {
  TempDir t;
  const std::string p = t.write("n.txt", "1,nan,inf\n");
  const ExpmapSequence s = read_expmap_text(p, 3, true);
  EXPECT_TRUE(std::isnan(s.data[1]));
  EXPECT_TRUE(std::isinf(s.data[2]));
  EXPECT_THROW(read_expmap_text(t.write("x.txt", "1,zz,3\n"), 3, true), rc::Error);
}

TEST(ExpmapText, WriteReadRoundTripIsExact) {
  TempDir t;
  std::mt19937_64 g(1);
  std::uniform_real_distribution<double> u(-4, 4);
  ExpmapSequence s;
  s.frames = 37;
  s.values_per_frame = 99;
  for (int i = 0; i < 37 * 99; ++i) s.data.push_back(u(g) * std::pow(10.0, static_cast<int>(u(g) * 20)));
  s.data[5] = -0.0;
  s.data[6] = 5e-324;  // smallest subnormal
  const std::string p = t.file("out.txt");
  write_expmap_text(p, s);
  const ExpmapSequence b = read_expmap_text(p, 99);
  ASSERT_EQ(b.frames, 37);
  for (size_t i = 0; i < s.data.size(); ++i) EXPECT_EQ(b.data[i], s.data[i]) << i;
  EXPECT_TRUE(std::signbit(b.data[5]));
}

TEST(ExpmapText, FailedWriteLeavesNoFile) {
  TempDir t;
  ExpmapSequence s;
  s.frames = 1;
  s.values_per_frame = 3;
  s.data = {1, 2, 3};
  const std::string bad = t.file("no_such_dir/out.txt");
  EXPECT_THROW(write_expmap_text(bad, s), rc::Error);
  EXPECT_FALSE(std::filesystem::exists(bad));
  s.data[1] = NAN;
  const std::string p = t.file("nan.txt");
  EXPECT_THROW(write_expmap_text(p, s), rc::Error);
  EXPECT_FALSE(std::filesystem::exists(p));
  s.data = {1, 2};
  EXPECT_THROW(write_expmap_text(p, s), rc::Error);  // shape mismatch
  // An existing file is replaced only by a complete write.
  s.data = {1, 2, 3};
  write_expmap_text(p, s);
  s.data[0] = NAN;
  EXPECT_THROW(write_expmap_text(p, s), rc::Error);
  EXPECT_EQ(rc::testing::read_all(p), "1,2,3\n");
  size_t entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(t.path())) entries += e.is_regular_file() ? 1 : 0;
  EXPECT_EQ(entries, 1u);  // no temporary files left behind
}

TEST(ExpmapText, Downsample) {
  ExpmapSequence s;
  s.frames = 5;
  s.values_per_frame = 2;
  s.data = {0, 0, 1, 1, 2, 2, 3, 3, 4, 4};
  const ExpmapSequence d = downsample(s, 2);
  EXPECT_EQ(d.frames, 3);  // ceil(5/2), Python x[0::2]
  EXPECT_EQ(d.data, (std::vector<double>{0, 0, 2, 2, 4, 4}));
  EXPECT_EQ(downsample(s, 1).data, s.data);
  EXPECT_EQ(downsample(s, 7).frames, 1);
  EXPECT_THROW(downsample(s, 0), rc::Error);
  const std::string path = rc::testing::data_dir() + "/h36m/S5/walking_1.txt";
  RC_REQUIRE_PATH(path);
  const ExpmapSequence w = read_expmap_text(path, 99);
  const ExpmapSequence h = downsample(w, 2);
  EXPECT_EQ(h.frames, 1500);
  EXPECT_EQ(h.frame(7)[40], w.frame(14)[40]);
}

// Files written here state their rate in a first line the reader understands; files without
// it (the datasets') have fps 0 (50 Hz by protocol); a malformed rate line is refused.
TEST(ExpmapText, FrameRateHeaderLine) {
  ExpmapSequence s;
  s.frames = 2;
  s.values_per_frame = 3;
  s.data = {1, 2, 3, 4, 5, 6};
  s.fps = 25;
  const std::string text = format_expmap_text(s, "x.txt");
  EXPECT_EQ(text, "# frame rate: 25 Hz\n1,2,3\n4,5,6\n");
  const ExpmapSequence back = parse_expmap_text(text, "x.txt", 3);
  EXPECT_EQ(back.fps, 25.0);
  EXPECT_EQ(back.frames, 2);
  EXPECT_EQ(back.data, s.data);
  EXPECT_EQ(parse_expmap_text("1,2,3\n", "d.txt", 3).fps, 0.0);
  EXPECT_EQ(parse_expmap_text("# any comment\n# frame rate: 12.5 Hz\n1,2,3\n", "c.txt", 3).fps, 12.5);
  EXPECT_TRUE(fails_with([&] { parse_expmap_text("# frame rate: fast Hz\n1,2,3\n", "b.txt", 3); },
                         {"b.txt:1: header '# frame rate: fast Hz', expected '# frame rate: R Hz'"}));
  EXPECT_TRUE(fails_with([&] { parse_expmap_text("# frame rate: -5 Hz\n1,2,3\n", "n.txt", 3); }, {"n.txt:1:", "> 0"}));
  // A '#' line after the first frame is not a header: refused as a value.
  EXPECT_TRUE(fails_with([&] { parse_expmap_text("1,2,3\n# frame rate: 25 Hz\n", "l.txt", 3); }, {"l.txt:2:"}));
}

}  // namespace
}  // namespace rc::motion
