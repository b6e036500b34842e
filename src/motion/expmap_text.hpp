// Reader and writer for the exponential-map text files of H3.6M (99 values per line) and CMU
// (117): one frame per line, comma-separated decimals (exponents allowed), no header
// (docs/protocols.md §1), except that files this project writes start with "# frame rate: R Hz"
// ('#' lines before the first frame are read as header comments). Values are parsed as double. Errors name the file and line.
// Does not interpret the values (see clip.hpp) and does not downsample on read.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rc::motion {

struct ExpmapSequence {
  int64_t frames = 0;
  int64_t values_per_frame = 0;
  std::vector<double> data;  // frames x values_per_frame, row-major
  std::string source;        // file it was read from (for messages)
  // Frames per second the file states in a first line "# frame rate: 25 Hz" (written when > 0),
  // 0 when it states none (the datasets' files: 50 Hz by protocol).
  double fps = 0.0;

  const double* frame(int64_t f) const;  // RC_ASSERT on range
};

// Every line must have exactly `expected_values` values (99 for H3.6M, 117 for CMU; 0 = take the
// first line's count). Empty file, wrong counts, non-numeric tokens, NaN/Inf, empty fields
// (e.g. a trailing comma) are rc::Error naming file and line. CRLF line ends are accepted.
ExpmapSequence read_expmap_text(const std::string& path, int64_t expected_values);
// Same; with allow_nonfinite, NaN/Inf tokens are kept (for `reschunk inspect`), other text is
// still refused.
ExpmapSequence read_expmap_text(const std::string& path, int64_t expected_values, bool allow_nonfinite);
// Parses text already in memory; `name` stands for the file in messages.
ExpmapSequence parse_expmap_text(const std::string& text, const std::string& name, int64_t expected_values);
// Writes each value as its shortest exact text (round-trips exactly) to a temporary file renamed into place.
void write_expmap_text(const std::string& path, const ExpmapSequence& seq);
// The text write_expmap_text writes; `name` stands for the file in messages.
std::string format_expmap_text(const ExpmapSequence& seq, const std::string& name);
// Keeps frames 0, step, 2 step, ... (Python x[0::step]); step >= 1.
ExpmapSequence downsample(const ExpmapSequence& seq, int step);

}  // namespace rc::motion
