// File helpers for the motion readers/writers (see text_io.hpp): whole-file read, atomic write
// via temporary file + rename, strict finite-double parsing with std::from_chars.
#include "motion/text_io.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "core/error.hpp"
#include "core/input_file.hpp"

namespace rc::motion {

std::string read_text_file(const std::string& path) {
  return core::read_input_file(path, "a motion file");
}

void write_text_file_atomic(const std::string& path, const std::string& content) {
  // A random suffix keeps two concurrent writers of the same path from sharing a temp file.
  std::random_device rd;
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, ".tmp%08x", static_cast<unsigned>(rd()));
  const std::string tmp = path + suffix;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) rc::fail(path + ": cannot open temporary file " + tmp + " for writing");
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      rc::fail(path + ": write error (disk full?)");
    }
  }
  // std::filesystem::rename replaces an existing target on every platform (std::rename does
  // not on Windows).
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    rc::fail(path + ": cannot rename temporary file into place (" + ec.message() + ")");
  }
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
