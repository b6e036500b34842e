// Helpers shared by the motion readers: whole-file reading, a strict number parser (end
// pointer, finiteness checked), its lenient twin and blank trimming. The writers write through io::write_file_atomic
// (io/atomic_file.hpp), so a failed write never leaves a partial output.
// Standard library only; no memory mapping.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace rc::motion {

// Reads the whole file; rc::Error naming `path` if it cannot be opened or read.
std::string read_text_file(const std::string& path);
// Parses the whole token as a finite double (decimal or exponent notation; no leading or
// trailing garbage). Returns false if it is not one.
bool parse_finite_double(std::string_view token, double* out);
// The readers' lenient mode (inspection): the whole token as any number strtod reads, NaN and
// Inf included. Returns false if it is not one.
bool parse_any_double(std::string_view token, double* out);
// `s` without leading and trailing blanks (space, tab, carriage return).
std::string_view trim_blanks(std::string_view s);

// The header line with which the text files written here (expmap text, CSV) state their frame
// rate: "# frame rate: R Hz\n", R as the shortest text that reads back to `fps`.
std::string frame_rate_line(double fps);
// A '#' header line (blanks trimmed) of such a file: sets *fps and returns true for the rate line,
// returns false for any other comment. A line that starts "# frame rate" but is not
// "# frame rate: R Hz" with R finite and > 0, or a second rate line (*fps already > 0), is an
// rc::Error starting with `where` (FILE:LINE).
bool read_frame_rate_line(std::string_view line, const std::string& where, double* fps);

}  // namespace rc::motion
