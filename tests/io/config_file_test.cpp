// `key = value` parser: comments, errors naming file and line, typed getters, unknown keys.
#include "io/config_file.hpp"

#include <gtest/gtest.h>

#include "core/error.hpp"

namespace rc::io {
namespace {

std::string error_of(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const rc::Error& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigFile, ParsesValuesAndComments) {
  const auto kv = parse_key_values("# header\n\nhidden = 64   # width\n  lr=0.001\nname = a b\r\n", "a.cfg");
  ASSERT_EQ(kv.size(), 3u);
  EXPECT_EQ(kv[0].key, "hidden");
  EXPECT_EQ(kv[0].value, "64");
  EXPECT_EQ(kv[0].line, 3);
  EXPECT_EQ(kv[1].value, "0.001");
  EXPECT_EQ(kv[2].value, "a b");
}

TEST(ConfigFile, SyntaxErrorsNameFileAndLine) {
  EXPECT_EQ(error_of([] { parse_key_values("a = 1\nnot a pair\n", "x.cfg"); }), "x.cfg:2: expected 'key = value', found 'not a pair'");
  EXPECT_EQ(error_of([] { parse_key_values("a = 1\na = 2\n", "x.cfg"); }), "x.cfg:2: key 'a' given twice (first on line 1)");
  EXPECT_EQ(error_of([] { parse_key_values("Hidden = 1\n", "x.cfg"); }),
            "x.cfg:1: bad key 'Hidden' (lower-case letters, digits, '_' and '.' only)");
  EXPECT_EQ(error_of([] { parse_key_values("a =\n", "x.cfg"); }), "x.cfg:1: key 'a' has no value");
}

TEST(ConfigFile, TypedGettersAndRanges) {
  KeyValueReader r(parse_key_values("n = 12\nx = 2.5e-4\nb = yes\nl = 0, 1,1\nc = gumbel\nbad = 1.5\nneg = -3\n", "c.cfg"), "c.cfg");
  int n = 0;
  EXPECT_TRUE(r.get_int("n", n, 1, 100));
  EXPECT_EQ(n, 12);
  double x = 0;
  EXPECT_TRUE(r.get_double("x", x, 0, 1));
  EXPECT_DOUBLE_EQ(x, 2.5e-4);
  bool b = false;
  EXPECT_TRUE(r.get_bool("b", b));
  EXPECT_TRUE(b);
  std::vector<int> l;
  EXPECT_TRUE(r.get_int_list("l", l, 0, 1));
  EXPECT_EQ(l, (std::vector<int>{0, 1, 1}));
  std::string c;
  EXPECT_TRUE(r.get_choice("c", c, {"gumbel", "noise_free"}));
  int absent = 7;
  EXPECT_FALSE(r.get_int("absent", absent, 0, 10));
  EXPECT_EQ(absent, 7);
  int bad = 0;
  EXPECT_EQ(error_of([&] { r.get_int("bad", bad, 0, 10); }), "c.cfg:6: key 'bad': expected an integer in [0, 10], found '1.5'");
  EXPECT_EQ(error_of([&] { r.get_int("neg", bad, 0, 10); }), "c.cfg:7: key 'neg': expected an integer in [0, 10], found '-3'");
}

TEST(ConfigFile, UnknownKeyIsAnError) {
  KeyValueReader r(parse_key_values("hidden = 8\nhiden = 9\n", "u.cfg"), "u.cfg");
  int h = 0;
  r.get_int("hidden", h, 1, 100);
  EXPECT_EQ(error_of([&] { r.finish(); }), "u.cfg:2: unknown key 'hiden'");
}

TEST(ConfigFile, BadChoiceListsAllowedValues) {
  KeyValueReader r(parse_key_values("mode = fast\n", "m.cfg"), "m.cfg");
  std::string s;
  EXPECT_EQ(error_of([&] { r.get_choice("mode", s, {"a", "b"}); }), "m.cfg:1: key 'mode': expected one of a | b, found 'fast'");
}

}  // namespace
}  // namespace rc::io
