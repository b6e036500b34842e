// core::quote_untrusted: escaping and truncation of outside text in error messages.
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

}  // namespace
}  // namespace rc::core
