// core::quote_untrusted, shown_path and one_line: escaping and truncation of outside text (file
// contents, flags, file names) in error messages.
#include "core/quote.hpp"

#include <gtest/gtest.h>

#include <string>

namespace rc::core {
namespace {

TEST(QuoteUntrusted, PlainTextIsQuotedUnchanged) {
  EXPECT_EQ(quote_untrusted("Hips"), "'Hips'");
  EXPECT_EQ(quote_untrusted("left arm 2"), "'left arm 2'");
  EXPECT_EQ(quote_untrusted(""), "''");
}

TEST(QuoteUntrusted, ControlAndHighBytesAreEscaped) {
  EXPECT_EQ(quote_untrusted(std::string("a\0b", 3)), "'a\\x00b'");
  EXPECT_EQ(quote_untrusted("x\r\n\t"), "'x\\x0d\\x0a\\x09'");
  EXPECT_EQ(quote_untrusted("\x1b[2J"), "'\\x1b[2J'");  // a terminal escape stays inert
  EXPECT_EQ(quote_untrusted("\x7f\xff\xc3\xa9"), "'\\x7f\\xff\\xc3\\xa9'");
  EXPECT_EQ(quote_untrusted("it's a\\b"), "'it\\'s a\\\\b'");
}

TEST(QuoteUntrusted, LongTextIsCutAfterMaxBytes) {
  const std::string forty(40, 'a');
  EXPECT_EQ(quote_untrusted(forty), "'" + forty + "'");           // exactly the limit: no cut
  EXPECT_EQ(quote_untrusted(forty + "b"), "'" + forty + "'...");  // one more: cut and marked
  EXPECT_EQ(quote_untrusted("abcdef", 3), "'abc'...");
  // A megabyte of NULs gives a short message: at most 4 output bytes per kept byte.
  const std::string big(1 << 20, '\0');
  EXPECT_LE(quote_untrusted(big).size(), 4u * 40u + 5u);
  EXPECT_EQ(quote_untrusted(big).find('\0'), std::string::npos);
}

// File names: plain ones unchanged (messages keep the usual "path:line:" form), anything with
// control bytes, spaces, quotes or more than kShownPathBytes bytes quoted and cut.
TEST(ShownPath, PlainPathsStayAndOthersAreQuotedAndCut) {
  EXPECT_EQ(shown_path("run/last.ckpt"), "run/last.ckpt");
  EXPECT_EQ(shown_path("/data/h36m/S5/walking_1.txt"), "/data/h36m/S5/walking_1.txt");
  EXPECT_EQ(shown_path("my clip.bvh"), "'my clip.bvh'");
  EXPECT_EQ(shown_path("evil\n\x1b[2J.bvh"), "'evil\\x0a\\x1b[2J.bvh'");
  EXPECT_EQ(shown_path(""), "''");
  const std::string at_limit(kShownPathBytes, 'a');
  EXPECT_EQ(shown_path(at_limit), at_limit);
  const std::string long_path = "d/" + std::string(10000, '\x01') + ".bvh";
  const std::string shown = shown_path(long_path);
  EXPECT_LE(shown.size(), 4 * kShownPathBytes + 5);
  EXPECT_EQ(shown.substr(shown.size() - 4), "'...");
  for (char c : shown) EXPECT_TRUE(c >= 0x20 && c < 0x7f);
}

// The front end's guard: one line, bounded, project text (UTF-8 included) unchanged.
TEST(OneLine, EscapesControlBytesAndCuts) {
  EXPECT_EQ(one_line("a.tns:3:1: expected f32"), "a.tns:3:1: expected f32");
  EXPECT_EQ(one_line("x\ny\rz\x1b"), "x\\x0ay\\x0dz\\x1b");
  EXPECT_EQ(one_line("\xc3\x97 ok"), "\xc3\x97 ok");
  EXPECT_EQ(one_line(std::string(3000, 'm'), 100), std::string(100, 'm') + "...");
}

}  // namespace
}  // namespace rc::core
