// Reading a whole input file named by the user, with the checks every reader needs before it
// trusts the bytes: the path exists, is not a folder, and is not larger than a limit (a regular
// file's size is checked before anything is allocated; a device or pipe is read in pieces and
// stopped at the limit). Every failure is an rc::Error naming the path and what was expected,
// e.g. "run/last.ckpt: is a folder, expected a checkpoint file". No memory mapping, no OS calls.
#pragma once

#include <cstdint>
#include <string>

namespace rc::core {

// Largest input file any reader accepts (2 GiB): far above every real file of the project
// (an H3.6M text file is ~5 MB, a paper-size checkpoint ~100 MB), small enough to allocate.
inline constexpr uint64_t kMaxInputFileBytes = uint64_t{2} << 30;

// `what` describes the expected file for messages ("a tns file", "a config file").
std::string read_input_file(const std::string& path, const std::string& what,
                            uint64_t max_bytes = kMaxInputFileBytes);

// rc::Error unless `path` can be read as a file: it exists and is not a folder.
void check_input_file(const std::string& path, const std::string& what);

// rc::Error if `path` exists and is not a folder (for outputs that must be folders: train --out).
void check_output_folder(const std::string& path, const std::string& what);

}  // namespace rc::core
