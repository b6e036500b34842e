// Numbers as text: the shortest decimal that reads back as exactly the same value
// (std::to_chars), so files stay lossless and readable: 0.9 rather than 0.90000000000000002.
#pragma once

#include <charconv>
#include <cstdio>
#include <string>
#include <type_traits>

namespace rc::core {

// float and double (a float prints as the shortest text of the float, e.g. 0.9, not 0.899999976).
template <typename T>
  requires std::is_floating_point_v<T>
std::string shortest_text(T v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

// v with exactly `decimals` digits after the point ("%.*f"), for tables of rounded figures.
inline std::string fixed_text(double v, int decimals) {
  char buf[512];  // the widest double, 1.8e308, has 309 digits before the point
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace rc::core
