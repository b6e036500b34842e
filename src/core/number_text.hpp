// Numbers as text: the shortest decimal that reads back as exactly the same value
// (std::to_chars), so files stay lossless and readable: 0.9 rather than 0.90000000000000002.
#pragma once

#include <charconv>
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

}  // namespace rc::core
