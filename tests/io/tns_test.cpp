// Tests for the tns v1 reader/writer: exact float32 round trips (incl. -0, subnormals, inf,
// nan), i64 extremes, scalars, zero-size dimensions, comments, every class of malformed input
// (each error must name the file, the line and what was expected), atomic writes, and reads of
// the oracle's bundles (tiny.tns content; small.tns parse speed).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>

#include "core/error.hpp"
#include "io/tns.hpp"
#include "support/paths.hpp"

namespace rc::io {

using core::Bundle;
using core::IntTensor;
using core::Shape;
using core::Tensor;
namespace {

namespace fs = std::filesystem;

// Expects parse_tns(text) to throw an rc::Error whose message contains every `needle`.
void expect_parse_error(const std::string& text, std::initializer_list<std::string> needles) {
  try {
    parse_tns(text, "bad.tns");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const rc::Error& e) {
    const std::string what = e.what();
    for (const std::string& n : needles) EXPECT_NE(what.find(n), std::string::npos) << "message: " << what << "\nmissing: " << n;
  }
}

fs::path temp_dir() {
  const fs::path dir = fs::temp_directory_path() / ("rc_tns_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
                                                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(dir);
  return dir;
}

TEST(Tns, ParsesTheFormatExample) {
  const std::string text =
      "tns 1\n# made by make_bundle.py\nconfig.num_joints i64 0\n21\nx f32 3 2 3 2\n"
      "0.100000001 -2 3.5 0 0.25 7\n1 2 3 4 5 6\n";
  const Bundle b = parse_tns(text, "example.tns");
  EXPECT_EQ(b.names(), (std::vector<std::string>{"config.num_joints", "x"}));
  EXPECT_EQ(b.i64_scalar("config.num_joints"), 21);
  EXPECT_EQ(b.i64("config.num_joints").shape(), Shape{});
  const Tensor& x = b.f32("x");
  EXPECT_EQ(x.shape(), (Shape{2, 3, 2}));
  EXPECT_EQ(x[0], 0.1f);
  EXPECT_EQ(x[1], -2.0f);
  EXPECT_EQ(x[11], 6.0f);
  EXPECT_EQ(b.comments, (std::vector<std::string>{"made by make_bundle.py"}));
  EXPECT_EQ(b.source, "example.tns");
}

TEST(Tns, RoundTripsFloat32BitExactly) {
  const float values[] = {0.1f,
                          -0.0f,
                          0.0f,
                          1.0f / 3.0f,
                          std::numeric_limits<float>::max(),
                          std::numeric_limits<float>::lowest(),
                          std::numeric_limits<float>::min(),
                          std::numeric_limits<float>::denorm_min(),
                          1.17549421e-38f,   // subnormal
                          std::numeric_limits<float>::infinity(),
                          -std::numeric_limits<float>::infinity(),
                          16777217.0f,
                          123456.789f,
                          -2.5e-20f};
  const int n = static_cast<int>(sizeof(values) / sizeof(values[0]));
  Bundle b;
  b.set("v", Tensor(Shape{n}, std::vector<float>(values, values + n)));
  b.set("nan", Tensor::scalar(std::numeric_limits<float>::quiet_NaN()));
  const Bundle back = parse_tns(format_tns(b), "mem");
  const Tensor& v = back.f32("v");
  ASSERT_EQ(v.numel(), n);
  for (int i = 0; i < n; ++i) {
    const float got = v[i];
    EXPECT_EQ(0, std::memcmp(&got, &values[i], sizeof(float))) << i << ": " << values[i] << " vs " << got;
  }
  EXPECT_TRUE(std::isnan(back.f32_scalar("nan")));
}

TEST(Tns, AcceptsInfNanAndSignedTokens) {
  const Bundle b = parse_tns("tns 1\nv f32 1 6\ninf -inf nan -0 +1.5 1e-3\nk i64 1 2\n+7 -9223372036854775808\n", "t");
  const Tensor& v = b.f32("v");
  EXPECT_TRUE(std::isinf(v[0]) && v[0] > 0);
  EXPECT_TRUE(std::isinf(v[1]) && v[1] < 0);
  EXPECT_TRUE(std::isnan(v[2]));
  EXPECT_TRUE(v[3] == 0.0f && std::signbit(v[3]));
  EXPECT_EQ(v[4], 1.5f);
  EXPECT_EQ(v[5], 1e-3f);
  EXPECT_EQ(b.i64("k")[0], 7);
  EXPECT_EQ(b.i64("k")[1], std::numeric_limits<int64_t>::min());
}

TEST(Tns, RoundTripsI64ScalarsZeroSizeAndOrder) {
  Bundle b;
  b.comments = {"provenance: unit test", "", "second line"};
  b.set("z.last", IntTensor(Shape{3}, std::vector<int64_t>{std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::min(), 0}));
  b.set("a/first", Tensor::scalar(2.5f));
  b.set("empty", Tensor(Shape{3, 0, 2}));
  b.set("empty1", IntTensor(Shape{0}));
  b.set("big", Tensor(Shape{5, 7}, 1.25f));   // spans several lines of 8 values
  b.set("a/first", Tensor::scalar(-1.0f));    // replacing keeps the position
  const std::string text = format_tns(b);
  const Bundle back = parse_tns(text, "mem");
  EXPECT_EQ(back.names(), (std::vector<std::string>{"z.last", "a/first", "empty", "empty1", "big"}));
  EXPECT_EQ(back.comments, b.comments);
  EXPECT_EQ(back.i64("z.last").values(), b.i64("z.last").values());
  EXPECT_EQ(back.f32_scalar("a/first"), -1.0f);
  EXPECT_EQ(back.f32("a/first").shape(), Shape{});
  EXPECT_EQ(back.f32("empty").shape(), (Shape{3, 0, 2}));
  EXPECT_EQ(back.f32("empty").numel(), 0);
  EXPECT_EQ(back.i64("empty1").shape(), Shape{0});
  EXPECT_EQ(back.f32("big").values(), b.f32("big").values());
  EXPECT_EQ(format_tns(back), text);
  // The writer's layout: header line, then 8 values per line.
  EXPECT_NE(text.find("\nbig f32 2 5 7\n1.25 1.25 1.25 1.25 1.25 1.25 1.25 1.25\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nempty f32 3 3 0 2\nempty1 i64 1 0\n"), std::string::npos) << text;
}

TEST(Tns, CommentsAndLayoutFreedom) {
  // Comments between tensors (also indented), values over several lines, CRLF line ends.
  // A whole comment line inside a value list is skipped too (as the oracle's tns.py does).
  const std::string text = "tns 1\r\n#c1\r\na f32 1 3\r\n1\r\n  2\r\n# c2\r\n  # c3\r\n\r\n3\tb i64 2 1 2 7 8\r\n";
  const Bundle b = parse_tns(text, "t");
  EXPECT_EQ(b.f32("a").values(), (std::vector<float>{1, 2, 3}));
  EXPECT_EQ(b.i64("b").values(), (std::vector<int64_t>{7, 8}));
  EXPECT_EQ(b.comments, (std::vector<std::string>{"c1", "c2", "c3"}));
}

TEST(Tns, RejectsMissingOrWrongFirstLine) {
  expect_parse_error("", {"bad.tns:1:", "tns 1"});
  expect_parse_error("x f32 0\n1\n", {"bad.tns:1:", "tns 1"});
  expect_parse_error("tns1\n", {"bad.tns:1:", "tns 1"});
  expect_parse_error("# comment first\ntns 1\n", {"bad.tns:1:", "tns 1"});
  expect_parse_error("tns 2\nx f32 0\n1\n", {"bad.tns:1:", "version", "2"});
}

TEST(Tns, RejectsBadHeaders) {
  expect_parse_error("tns 1\nbad$name f32 0\n1\n", {"bad.tns:2:", "tensor name", "bad$name"});
  expect_parse_error("tns 1\nx f64 0\n1\n", {"bad.tns:2:", "unknown dtype 'f64'", "f32 or i64"});
  expect_parse_error("tns 1\nx f32 two 1\n", {"bad.tns:2:", "number of dimensions", "two"});
  expect_parse_error("tns 1\nx f32 -1\n", {"bad.tns:2:", "number of dimensions"});
  expect_parse_error("tns 1\nx f32 1 -3\n", {"bad.tns:2:", "negative"});
  expect_parse_error("tns 1\nx f32 2 3 2.5\n1 2 3\n", {"bad.tns:2:", "dimension 1", "2.5"});
  expect_parse_error("tns 1\nx f32\n", {"bad.tns:2:", "end of file", "number of dimensions"});
  expect_parse_error("tns 1\nx\n", {"bad.tns:2:", "end of file", "dtype"});
}

TEST(Tns, RejectsWrongValueCounts) {
  // Truncated: the second tensor is missing values (reported at the end of the text).
  expect_parse_error("tns 1\na f32 0\n1\nx f32 2 2 2\n1 2 3\n", {"bad.tns:", "end of file", "'x'", "value 3 of 4"});
  // One value too many: the extra token is read as the next header and its dtype is missing.
  expect_parse_error("tns 1\nx f32 1 2\n1 2 3\n", {"bad.tns:3:", "end of file", "dtype"});
  // A value where a header should start.
  expect_parse_error("tns 1\nx f32 1 2\n1 2 3 4\n", {"bad.tns:3:", "unknown dtype '4'"});
}

TEST(Tns, RejectsNonNumericTokens) {
  expect_parse_error("tns 1\nx f32 1 3\n1 2x 3\n", {"bad.tns:3:", "value of 'x'", "2x"});
  expect_parse_error("tns 1\nx f32 1 3\n1\n2 # 3\n", {"bad.tns:4:", "'#'"});
  expect_parse_error("tns 1\nk i64 1 2\n1 1.5\n", {"bad.tns:3:", "value of 'k'", "1.5"});
  expect_parse_error("tns 1\nk i64 0\n99999999999999999999\n", {"bad.tns:3:", "int64"});
  expect_parse_error("tns 1\nx f32 0\n1e60\n", {"bad.tns:3:", "float32 range"});
  expect_parse_error("tns 1\nx f32 0\nabc\n", {"bad.tns:3:", "abc"});
}

TEST(Tns, RejectsDuplicateNames) {
  expect_parse_error("tns 1\nx f32 0\n1\n\nx i64 0\n2\n", {"bad.tns:5:", "duplicate", "'x'"});
}

TEST(Tns, RefusesAbsurdDimensionsBeforeAllocating) {
  // 10^22 values (overflows int64) and 10^12 values in a tiny file: refused from the header.
  expect_parse_error("tns 1\nx f32 2 100000000000 100000000000\n1 2\n", {"bad.tns:2:", "'x'", "cannot hold"});
  expect_parse_error("tns 1\nx f32 3 10000 10000 10000\n1 2\n", {"bad.tns:2:", "'x'", "cannot hold"});
  expect_parse_error("tns 1\nx f32 70 1\n", {"bad.tns:2:", "number of dimensions"});
  // A zero dimension after others whose product overflows int64 (found by fuzz_tns: the tensor
  // computed its size left to right and overflowed before reaching the 0).
  expect_parse_error("tns 1\nx i64 3 4294967296 4294967296 0\n", {"bad.tns:2:", "'x'", "cannot hold"});
}

TEST(Tns, BundleAccessorsNameTheProblem) {
  const Bundle b = parse_tns("tns 1\nx f32 1 2\n1 2\nk i64 0\n3\n", "acc.tns");
  EXPECT_TRUE(b.has("x"));
  EXPECT_TRUE(b.has_f32("x"));
  EXPECT_FALSE(b.has_i64("x"));
  EXPECT_FALSE(b.has("y"));
  try {
    b.f32("y");
    ADD_FAILURE();
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("acc.tns"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'y'"), std::string::npos);
  }
  EXPECT_THROW(b.i64("x"), rc::Error);
  EXPECT_THROW(b.f32("k"), rc::Error);
  EXPECT_THROW(b.f32_scalar("x"), rc::Error);   // two values
  EXPECT_EQ(b.i64_scalar("k"), 3);
  Bundle w;
  EXPECT_THROW(w.set("has space", Tensor::scalar(1.0f)), rc::Error);
  EXPECT_THROW(w.set("", IntTensor(Shape{})), rc::Error);
}

TEST(Tns, WritesAtomicallyAndReadsBack) {
  const fs::path dir = temp_dir();
  const fs::path path = dir / "out.tns";
  Bundle b;
  b.comments = {"written by a test"};
  b.set("x", Tensor(Shape{2, 2}, std::vector<float>{1, 2, 3, 4}));
  write_tns(path.string(), b);
  EXPECT_TRUE(fs::exists(path));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no temporary left
  const Bundle back = read_tns(path.string());
  EXPECT_EQ(back.f32("x").values(), b.f32("x").values());
  EXPECT_EQ(back.source, path.string());
  // Overwriting replaces the whole file.
  b.set("x", Tensor(Shape{1}, 9.0f));
  write_tns(path.string(), b);
  EXPECT_EQ(read_tns(path.string()).f32("x").values(), std::vector<float>{9.0f});
  // A failed write (missing folder) throws and leaves nothing behind.
  const fs::path missing = dir / "no_such_dir" / "out.tns";
  EXPECT_THROW(write_tns(missing.string(), b), rc::Error);
  EXPECT_FALSE(fs::exists(missing));
  // An unwritable bundle (multi-line comment) leaves the old file intact.
  Bundle bad = b;
  bad.comments = {"two\nlines"};
  EXPECT_THROW(write_tns(path.string(), bad), rc::Error);
  EXPECT_EQ(read_tns(path.string()).f32("x").values(), std::vector<float>{9.0f});
  // Reading a missing file names it.
  try {
    read_tns((dir / "absent.tns").string());
    ADD_FAILURE();
  } catch (const rc::Error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.tns"), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(Tns, ReadsTheOracleTinyBundle) {
  const std::string path = rc::testing::shared_dir() + "/oracle/bundles/tiny.tns";
  RC_REQUIRE_PATH(path);
  const Bundle b = read_tns(path);
  // Values below are as printed in the file (grep the names in tiny.tns).
  EXPECT_EQ(b.i64_scalar("config.num_joints"), 5);
  EXPECT_EQ(b.i64("config.chunk_lengths").values(), (std::vector<int64_t>{2, 2, 2, 2, 2, 2}));
  EXPECT_EQ(b.f32_scalar("config.gumbel_tau"), 0.5f);
  EXPECT_EQ(b.f32_scalar("config.gumbel_eps"), 1.00000001e-10f);
  const Tensor& x = b.f32("x");
  EXPECT_EQ(x.shape(), (Shape{8, 15, 12}));
  EXPECT_EQ(x[0], 0.131162301f);
  EXPECT_EQ(x[1], 0.113958754f);
  EXPECT_EQ(x[x.numel() - 1], -0.921789706f);
  EXPECT_EQ(b.f32("joint_grouping.edge2node_mat").shape(), (Shape{5, 20}));
  EXPECT_EQ(b.names().size(), 2516u);   // number of tensors, as counted by the oracle's tns.py
  EXPECT_FALSE(b.comments.empty());
  EXPECT_EQ(b.comments[0].rfind("ResChunk crosscheck bundle", 0), 0u) << b.comments[0];
  // Writing it back and re-reading gives identical values (writer and reader agree).
  const Bundle again = parse_tns(format_tns(b), "mem");
  EXPECT_EQ(again.f32("x").values(), x.values());
}

TEST(Tns, ParsesTheSmallBundleQuickly) {
  const std::string path = rc::testing::shared_dir() + "/oracle/bundles/small.tns";
  RC_REQUIRE_PATH(path);
  const auto t0 = std::chrono::steady_clock::now();
  const Bundle b = read_tns(path);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(b.names().size(), 1951u);                 // counted by the oracle's tns.py
  EXPECT_EQ(b.f32("x").shape(), (Shape{8, 63, 25}));
  // 16 MB, 1.46 M values: well under 2 s even on a loaded 2-core machine (typically ~0.1-0.2 s).
  EXPECT_LT(seconds, 2.0 * rc::testing::time_scale()) << "read_tns(small.tns) took " << seconds << " s";
  std::cout << "[ info ] read_tns(small.tns): " << seconds << " s\n";
}

}  // namespace
}  // namespace rc::io
