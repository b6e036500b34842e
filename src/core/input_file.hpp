// Reading a whole input file named by the user, with the checks every reader needs before it
// trusts the bytes: the path exists and is a regular file (a folder, FIFO, device or socket is
// refused at once, and opening never blocks), and it is not larger than a limit (checked on the
// open file's size before anything is allocated; the read stops one byte past the limit should
// the file grow). No input is read from standard input. Every failure is an rc::Error naming the
// path and what was expected, e.g. "run/last.ckpt: cannot open: is a folder (expected a
// checkpoint file)"; a symlink loop is named as such. POSIX calls, no memory mapping.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace rc::core {

// Largest input file any reader accepts (2 GiB): far above every real file of the project
// (an H3.6M text file is ~5 MB, a paper-size checkpoint ~100 MB), small enough to allocate.
inline constexpr uint64_t kMaxInputFileBytes = uint64_t{2} << 30;

// `what` describes the expected file for messages ("a tns file", "a config file").
std::string read_input_file(const std::string& path, const std::string& what,
                            uint64_t max_bytes = kMaxInputFileBytes);

// rc::Error unless `path` can be read as a file: it exists and is a regular file.
void check_input_file(const std::string& path, const std::string& what);

// The first `n` bytes (fewer if the file is shorter) of a regular file, without blocking; empty
// when `path` cannot be opened or is not a regular file (for recognising a format by its magic).
std::string read_input_head(const std::string& path, size_t n);

// rc::Error if `path` exists and is not a folder (for outputs that must be folders: train --out).
void check_output_folder(const std::string& path, const std::string& what);

}  // namespace rc::core
