// Distance of a float result from a double-precision reference in units in the last place of
// float at the reference (the subnormal spacing below the normal range). Used by the fast-math
// test and by data_tools/check_fast_math.cpp.
#pragma once

#include <cmath>
#include <limits>

namespace rc::test {

inline double ulp_error(float y, double ref) {
  double ulp = std::numeric_limits<float>::denorm_min();
  if (std::fabs(ref) >= double(std::numeric_limits<float>::min())) {
    int e = 0;
    std::frexp(std::fabs(ref), &e);
    ulp = std::ldexp(1.0, e - 24);
  }
  return std::fabs(double(y) - ref) / ulp;
}

}  // namespace rc::test
