// motion_output_format (see motion_output.hpp).
#include "app/motion_output.hpp"

#include <optional>

#include "core/error.hpp"
#include "core/file_extension.hpp"
#include "core/quote.hpp"
#include "io/atomic_file.hpp"

namespace rc::app {
namespace {

std::optional<MotionFormat> parse_format(const std::string& name) {
  if (name == "bvh") return MotionFormat::bvh;
  if (name == "expmap") return MotionFormat::expmap;
  if (name == "csv") return MotionFormat::csv;
  return std::nullopt;
}

std::optional<MotionFormat> format_of_extension(const std::string& path) {
  const std::string e = core::lower_extension(path);
  if (e == ".bvh") return MotionFormat::bvh;
  if (e == ".txt") return MotionFormat::expmap;
  if (e == ".csv") return MotionFormat::csv;
  return std::nullopt;
}

}  // namespace

const char* motion_format_name(MotionFormat f) {
  return f == MotionFormat::bvh ? "bvh" : f == MotionFormat::expmap ? "expmap" : "csv";
}

MotionFormat motion_output_format(const std::string& out, const std::string& to, bool to_flag) {
  std::optional<MotionFormat> by_to;
  if (!to.empty()) {
    by_to = parse_format(to);
    if (!by_to) fail("--to expects bvh, expmap or csv, got " + core::quote_untrusted(to));
  }
  const bool standard_output = io::is_standard_output(out);
  const std::optional<MotionFormat> by_ext = standard_output ? std::nullopt : format_of_extension(out);
  if (by_to && by_ext && *by_to != *by_ext)
    fail("--to " + to + " but --out " + core::quote_untrusted(out) + " ends in a " + motion_format_name(*by_ext) +
         " extension; name the output ." + (*by_to == MotionFormat::expmap ? std::string("txt") : to) + " or drop --to");
  if (by_to) return *by_to;
  if (by_ext) return *by_ext;
  if (standard_output) return MotionFormat::csv;
  fail("--out " + core::quote_untrusted(out) + ": cannot tell the output format from the extension, expected .bvh, .txt (expmap text) "
       "or .csv" + (to_flag ? std::string(", or --to") : std::string()));
}

}  // namespace rc::app
