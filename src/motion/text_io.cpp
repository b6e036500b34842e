// Helpers for the motion readers (see text_io.hpp): whole-file read, strict finite-double
// parsing with std::from_chars.
#include "motion/text_io.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/number_text.hpp"
#include "core/quote.hpp"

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

bool parse_any_double(std::string_view token, double* out) {
  if (token.empty()) return false;
  const std::string s(token);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  *out = v;
  return true;
}

std::string_view trim_blanks(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

namespace {
constexpr std::string_view kRateStart = "# frame rate", kRatePrefix = "# frame rate: ", kRateUnit = " Hz";
}  // namespace

std::string frame_rate_line(double fps) { return std::string(kRatePrefix) + core::shortest_text(fps) + std::string(kRateUnit) + "\n"; }

bool read_frame_rate_line(std::string_view line, const std::string& where, double* fps) {
  if (line.substr(0, kRateStart.size()) != kRateStart) return false;
  double hz = 0.0;
  const bool framed = line.size() >= kRatePrefix.size() + kRateUnit.size() && line.substr(0, kRatePrefix.size()) == kRatePrefix &&
                      line.substr(line.size() - kRateUnit.size()) == kRateUnit;
  if (!framed || !parse_finite_double(trim_blanks(line.substr(kRatePrefix.size(), line.size() - kRatePrefix.size() - kRateUnit.size())), &hz) ||
      !(hz > 0.0))
    rc::fail(where + ": header " + core::quote_untrusted(line) + ", expected '# frame rate: R Hz' with R a finite number > 0");
  if (*fps > 0.0) rc::fail(where + ": header " + core::quote_untrusted(line) + " states the frame rate a second time, expected one '# frame rate: R Hz' line");
  *fps = hz;
  return true;
}

}  // namespace rc::motion
