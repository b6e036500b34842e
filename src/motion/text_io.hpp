// File helpers shared by the motion readers and writers: whole-file reading with a size check,
// and atomic writing (temporary file in the same folder, then rename), so a failed write never
// leaves a partial output. Also a strict number parser (end pointer, finiteness checked).
// Standard library only; no memory mapping.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace rc::motion {

// Reads the whole file; rc::Error naming `path` if it cannot be opened or read.
std::string read_text_file(const std::string& path);
// Writes `content` to path + ".tmp<random>" and renames it onto `path`; rc::Error on failure
// (the temporary file is removed).
void write_text_file_atomic(const std::string& path, const std::string& content);
// Parses the whole token as a finite double (decimal or exponent notation; no leading or
// trailing garbage). Returns false if it is not one.
bool parse_finite_double(std::string_view token, double* out);

}  // namespace rc::motion
