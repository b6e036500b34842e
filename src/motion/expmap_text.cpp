// Exponential-map text files (docs/protocols.md §1): one frame per line, comma-separated doubles.
// A hand-written line scanner (no streams per value) so the 455 MB of H3.6M parse quickly;
// every token is checked for being a complete, finite number.
#include "motion/expmap_text.hpp"

#include <cmath>
#include <cstdlib>
#include <string_view>

#include "core/error.hpp"
#include "core/number_text.hpp"
#include "core/quote.hpp"
#include "io/atomic_file.hpp"
#include "motion/text_io.hpp"

namespace rc::motion {

namespace {

std::string show(std::string_view tok) { return core::quote_untrusted(tok); }

ExpmapSequence parse(const std::string& text, const std::string& path, int64_t expected_values,
                     bool allow_nonfinite) {
  if (expected_values < 0) rc::fail(path + ": expected value count must be >= 0");
  ExpmapSequence seq;
  seq.source = path;
  seq.values_per_frame = expected_values;
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) rc::fail(path + ": empty file, expected one frame per line");
  std::string_view all(text);
  size_t pos = 0;
  int64_t line_no = 0;
  while (pos < all.size()) {
    size_t end = all.find('\n', pos);
    if (end == std::string_view::npos) end = all.size();
    std::string_view line = all.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    const std::string where = path + ":" + std::to_string(line_no);
    if (seq.frames == 0 && !trim_blanks(line).empty() && trim_blanks(line).front() == '#') {  // a header line
      read_frame_rate_line(trim_blanks(line), where, &seq.fps);  // other '#' lines are comments
      continue;
    }
    if (trim_blanks(line).empty()) rc::fail(where + ": empty line, expected " + (seq.values_per_frame > 0 ? std::to_string(seq.values_per_frame) : std::string("comma-separated")) + " values");
    int64_t count = 0;
    size_t p = 0;
    while (true) {
      size_t comma = line.find(',', p);
      const bool last = comma == std::string_view::npos;
      if (last) comma = line.size();
      const std::string_view tok = trim_blanks(line.substr(p, comma - p));
      ++count;
      if (tok.empty())
        rc::fail(where + ": value " + std::to_string(count) + " is empty" + (last ? " (trailing comma?)" : " (two commas in a row?)"));
      double v = 0.0;
      if (!parse_finite_double(tok, &v)) {
        if (!allow_nonfinite) {
          rc::fail(where + ": value " + std::to_string(count) + " is " + show(tok) + ", expected a finite number");
        }
        // Lenient mode (inspection): keep NaN/Inf, still refuse text that is not a number.
        if (!parse_any_double(tok, &v)) rc::fail(where + ": value " + std::to_string(count) + " is " + show(tok) + ", expected a number");
      }
      seq.data.push_back(v);
      if (last) break;
      p = comma + 1;
    }
    if (seq.values_per_frame == 0) seq.values_per_frame = count;
    if (count != seq.values_per_frame)
      rc::fail(where + ": found " + std::to_string(count) + " values, expected " + std::to_string(seq.values_per_frame) +
               (expected_values == 0 ? " (the count of line 1)" : ""));
    ++seq.frames;
  }
  return seq;
}

}  // namespace

const double* ExpmapSequence::frame(int64_t f) const {
  RC_ASSERT(f >= 0 && f < frames, "ExpmapSequence::frame: index out of range");
  return data.data() + f * values_per_frame;
}

ExpmapSequence read_expmap_text(const std::string& path, int64_t expected_values) {
  return parse(read_text_file(path), core::shown_path(path), expected_values, false);
}

ExpmapSequence read_expmap_text(const std::string& path, int64_t expected_values, bool allow_nonfinite) {
  return parse(read_text_file(path), core::shown_path(path), expected_values, allow_nonfinite);
}

ExpmapSequence parse_expmap_text(const std::string& text, const std::string& name, int64_t expected_values) {
  return parse(text, name, expected_values, false);
}

void write_expmap_text(const std::string& path, const ExpmapSequence& seq) {
  io::write_file_atomic(path, format_expmap_text(seq, core::shown_path(path)));
}

std::string format_expmap_text(const ExpmapSequence& seq, const std::string& path) {
  if (seq.frames < 0 || seq.values_per_frame <= 0 ||
      static_cast<int64_t>(seq.data.size()) != seq.frames * seq.values_per_frame)
    rc::fail(path + ": cannot write expmap text: " + std::to_string(seq.data.size()) + " values for " +
             std::to_string(seq.frames) + " frames x " + std::to_string(seq.values_per_frame));
  std::string out;
  out.reserve(static_cast<size_t>(seq.data.size()) * 24 + 32);
  if (seq.fps > 0.0 && std::isfinite(seq.fps)) out += frame_rate_line(seq.fps);
  for (int64_t f = 0; f < seq.frames; ++f) {
    for (int64_t k = 0; k < seq.values_per_frame; ++k) {
      const double v = seq.data[static_cast<size_t>(f * seq.values_per_frame + k)];
      if (!std::isfinite(v))
        rc::fail(path + ": cannot write non-finite value at frame " + std::to_string(f) + ", value " + std::to_string(k));
      if (k) out += ',';
      out += core::shortest_text(v);
    }
    out += '\n';
  }
  return out;
}

ExpmapSequence downsample(const ExpmapSequence& seq, int step) {
  if (step < 1) rc::fail("downsample: step must be >= 1, got " + std::to_string(step));
  ExpmapSequence out;
  out.values_per_frame = seq.values_per_frame;
  out.source = seq.source;
  for (int64_t f = 0; f < seq.frames; f += step) {
    const double* src = seq.frame(f);
    out.data.insert(out.data.end(), src, src + seq.values_per_frame);
    ++out.frames;
  }
  return out;
}

}  // namespace rc::motion
