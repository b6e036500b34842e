// Helpers for the motion readers (see text_io.hpp): whole-file read, strict finite-double
// parsing with std::from_chars.
#include "motion/text_io.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/input_file.hpp"

namespace rc::motion {

std::string read_text_file(const std::string& path) {
  return core::read_input_file(path, "a motion file");
}

bool parse_finite_double(std::string_view token, double* out) {
  if (token.empty()) return false;
  const char* first = token.data();
  const char* last = token.data() + token.size();
  if (*first == '+') ++first;  // from_chars rejects a leading '+'; strtod accepts it
  if (first == last) return false;
  double v = 0.0;
  const auto res = std::from_chars(first, last, v, std::chars_format::general);
  if (res.ec != std::errc() || res.ptr != last) return false;
  if (!std::isfinite(v)) return false;
  *out = v;
  return true;
}

}  // namespace rc::motion
