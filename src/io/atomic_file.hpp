// The project's one way to write an output file: write_file_atomic(path, bytes).
//
// The bytes go to a new temporary file in the same directory as `path` with a name no other
// writer uses (PATH.tmp-XXXXXXXXXXXXXXXX, created exclusively), are flushed and closed with every
// step checked, and the temporary file is then renamed onto `path`. On any failure the temporary
// file is removed and rc::Error names `path`. So a reader never sees a half-written file under
// the final name, a failed write leaves the previous file (if any) untouched, and two writers of
// the same path never share a temporary file. Standard C++ only (C's fopen "x" mode,
// std::filesystem::rename); no fsync, so it protects against failed writes and crashes of this
// program, not against a power cut.
#pragma once

#include <string>
#include <string_view>

namespace rc::io {

void write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace rc::io
