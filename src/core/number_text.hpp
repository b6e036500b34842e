// Numbers as text: the shortest decimal that reads back as exactly the same value
// (std::to_chars), so files stay lossless and readable: 0.9 rather than 0.90000000000000002.
#pragma once

#include <charconv>
#include <string>

namespace rc::core {

inline std::string shortest_text(double v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

inline std::string shortest_text(float v) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

}  // namespace rc::core
