// Tests for src/motion/csv_motion.cpp: lossless write/read, and errors for ragged rows, bad or
// duplicate header names, non-numeric fields and NaN, each naming file and line.
#include "motion/csv_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "motion/temp_dir.hpp"

namespace rc::motion {
namespace {

using rc::testing::fails_with;
using rc::testing::TempDir;

TEST(CsvMotion, RoundTripIsLossless) {
  TempDir t;
  CsvTable a;
  a.columns = {"root_x", "root_y", "Hips_rx"};
  std::mt19937_64 g(2);
  std::normal_distribution<double> nd;
  a.rows = 50;
  for (int i = 0; i < 150; ++i) a.data.push_back(nd(g) * 1e3);
  a.data[4] = -0.0;
  a.data[7] = 1e-310;
  const std::string p = t.file("a.csv");
  write_csv_motion(p, a);
  const CsvTable b = read_csv_motion(p);
  EXPECT_EQ(b.columns, a.columns);
  EXPECT_EQ(b.rows, 50);
  for (size_t i = 0; i < a.data.size(); ++i) EXPECT_EQ(b.data[i], a.data[i]) << i;
  EXPECT_EQ(b.find("Hips_rx"), 2);
  EXPECT_EQ(b.find("nope"), -1);
  EXPECT_EQ(rc::testing::read_all(p).substr(0, 21), "root_x,root_y,Hips_rx");
}

TEST(CsvMotion, ParsesCrlfAndHeaderOnly) {
  const CsvTable a = parse_csv_motion("a,b\r\n1,2\r\n3e1,-4\r\n", "mem");
  EXPECT_EQ(a.rows, 2);
  EXPECT_EQ(a.data, (std::vector<double>{1, 2, 30, -4}));
  EXPECT_EQ(parse_csv_motion("a,b\n", "mem").rows, 0);
}

TEST(CsvMotion, Errors) {
  EXPECT_TRUE(fails_with([] { parse_csv_motion("a,b\n1,2\n3\n", "f.csv"); }, {"f.csv:3", "found 1 fields, expected 2"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("a,b\n1,2,3\n", "f.csv"); }, {"f.csv:2", "found 3 fields"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("a,,b\n", "f.csv"); }, {"f.csv:1", "header field 2"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("a,b c\n", "f.csv"); }, {"f.csv:1", "'b c'"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("a,a\n", "f.csv"); }, {"f.csv:1", "twice"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("a,b\n1,x\n", "f.csv"); }, {"f.csv:2", "column 'b'", "'x'"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("a,b\n1,nan\n", "f.csv"); }, {"f.csv:2", "'nan'"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("a,b\n1,2,\n", "f.csv"); }, {"f.csv:2", "found 3 fields"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("", "f.csv"); }, {"f.csv", "empty file"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("a\n1\n\n2\n", "f.csv"); }, {"f.csv:3", "empty line"}));
  // Lenient mode keeps NaN but still refuses text.
  EXPECT_TRUE(std::isnan(parse_csv_motion("a\nnan\n", "f.csv", true).data[0]));
  EXPECT_THROW(parse_csv_motion("a\nzz\n", "f.csv", true), rc::Error);
  TempDir t;
  CsvTable bad;
  bad.columns = {"a"};
  bad.rows = 1;
  bad.data = {NAN};
  const std::string p = t.file("bad.csv");
  EXPECT_TRUE(fails_with([&] { write_csv_motion(p, bad); }, {p, "non-finite"}));
  EXPECT_FALSE(std::filesystem::exists(p));
  bad.data = {1, 2};
  EXPECT_THROW(write_csv_motion(p, bad), rc::Error);
  bad.columns = {"a,b"};
  bad.data = {1};
  EXPECT_THROW(write_csv_motion(p, bad), rc::Error);
}

// The writer states a known rate in a first '# frame rate' line, which the reader returns; a
// table without it reads as before (fps 0); '#' lines are comments only before the header; a
// malformed or second rate line is refused naming file and line.
TEST(CsvMotion, FrameRateLine) {
  CsvTable a;
  a.columns = {"a", "b"};
  a.rows = 2;
  a.data = {1, 2, 3, 4.5};
  EXPECT_EQ(format_csv_motion(a), "a,b\n1,2\n3,4.5\n");
  a.fps = 12.5;
  const std::string text = format_csv_motion(a);
  EXPECT_EQ(text, "# frame rate: 12.5 Hz\na,b\n1,2\n3,4.5\n");
  const CsvTable b = parse_csv_motion(text, "x.csv");
  EXPECT_EQ(b.fps, 12.5);
  EXPECT_EQ(b.columns, a.columns);
  EXPECT_EQ(b.data, a.data);
  EXPECT_EQ(parse_csv_motion("a,b\n1,2\n", "x.csv").fps, 0.0);
  const CsvTable c = parse_csv_motion("# by hand\r\n# frame rate: 25 Hz\r\na\r\n7\r\n", "c.csv");
  EXPECT_EQ(c.fps, 25.0);
  EXPECT_EQ(c.rows, 1);
  EXPECT_TRUE(fails_with([] { parse_csv_motion("# frame rate: fast Hz\na\n1\n", "f.csv"); },
                         {"f.csv:1: header '# frame rate: fast Hz', expected '# frame rate: R Hz' with R a finite number > 0"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("# frame rate: 0 Hz\na\n1\n", "f.csv"); }, {"f.csv:1:", "> 0"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("# frame rate: inf Hz\na\n1\n", "f.csv"); }, {"f.csv:1:", "finite"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("# x\n# frame rate = 25\na\n1\n", "f.csv"); }, {"f.csv:2:", "'# frame rate = 25'"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("# frame rate: 25 Hz\n# frame rate: 25 Hz\na\n1\n", "f.csv"); },
                         {"f.csv:2:", "a second time"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("a\n# frame rate: 25 Hz\n1\n", "f.csv"); }, {"f.csv:2:", "expected a finite number"}));
  EXPECT_TRUE(fails_with([] { parse_csv_motion("# frame rate: 25 Hz\n", "f.csv"); }, {"f.csv: no header"}));
}

}  // namespace
}  // namespace rc::motion
