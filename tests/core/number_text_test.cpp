// core::shortest_text: the shortest decimal that reads back as exactly the same value; fixed_text.
#include "core/number_text.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>

namespace rc::core {
namespace {

TEST(NumberText, ShortestFormsOfFamiliarValues) {
  EXPECT_EQ(shortest_text(0.9), "0.9");              // %.17g would give 0.90000000000000002
  EXPECT_EQ(shortest_text(0.9f), "0.9");             // %.9g would give 0.899999976
  EXPECT_EQ(shortest_text(5e-4), "5e-04");           // std::to_chars: scientific when shorter
  EXPECT_EQ(shortest_text(1e-10f), "1e-10");
  EXPECT_EQ(shortest_text(0.30000000000000004), "0.30000000000000004");  // not 0.3: a different double
  EXPECT_EQ(shortest_text(-2.0), "-2");
}

TEST(NumberText, FixedDecimalsRoundToNearest) {
  EXPECT_EQ(fixed_text(12.345, 1), "12.3");
  EXPECT_EQ(fixed_text(0.125, 2), "0.12");   // 0.125 is exact: ties to even
  EXPECT_EQ(fixed_text(-0.04, 1), "-0.0");
  EXPECT_EQ(fixed_text(1e300, 0).size(), 301u);  // every digit, none cut
}

TEST(NumberText, EveryValueReadsBackExactly) {
  const double doubles[] = {1.0 / 3.0, 2.0 / 3.0, 1e-300, 123456.789, std::numeric_limits<double>::max(),
                            std::numeric_limits<double>::denorm_min()};
  for (double v : doubles) EXPECT_EQ(std::strtod(shortest_text(v).c_str(), nullptr), v) << shortest_text(v);
  const float floats[] = {1.0f / 3.0f, 0.1f, 3.14159265f, std::numeric_limits<float>::max(),
                          std::numeric_limits<float>::denorm_min()};
  for (float v : floats) EXPECT_EQ(std::strtof(shortest_text(v).c_str(), nullptr), v) << shortest_text(v);
}

}  // namespace
}  // namespace rc::core
