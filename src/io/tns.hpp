// tns v1 bundles: an ordered list of named f32 / i64 tensors in a text file (format:
// docs/tns.md, the oracle's format). This is how golden values, oracle bundles and model exports enter and leave the
// project; in memory they are a core::Bundle.
//
// Reading errors name the file, the line and what was expected. Writing goes to a temporary
// file that is renamed into place, so a failed write never leaves a complete-looking file.
#pragma once

#include <string>

#include "core/bundle.hpp"

namespace rc::io {

core::Bundle read_tns(const std::string& path);
core::Bundle parse_tns(const std::string& text, const std::string& source_name);
void write_tns(const std::string& path, const core::Bundle& bundle);
std::string format_tns(const core::Bundle& bundle);

}  // namespace rc::io
