// The project's one way to write an output file: write_file_atomic(path, bytes).
//
// What an output name may be (check_output_path, called by every command before it computes):
//   * a new file in an existing folder, or an existing regular file: written atomically, below;
//   * a symbolic link: followed (up to 40 links) and its final target written by these rules; the
//     link itself is never replaced; a loop is refused as one;
//   * "-" or "/dev/stdout": the bytes go to standard output, whatever it is (terminal, pipe, file);
//   * an existing character device (a terminal, /dev/null): written in place, never replaced;
//   * anything else that exists (a folder, a FIFO, a socket, a block device) is refused, as is a
//     name in a missing folder.
//
// Atomic writes: the bytes go to a new temporary file next to the target with a name no other
// writer uses (NAME.tmp-XXXXXXXXXXXXXXXX, NAME cut so the whole stays within 255 bytes, created
// exclusively), are written, fsync'ed and closed with every step checked, then the temporary
// file is renamed onto the target and the folder is fsync'ed. On any failure the temporary file
// is removed and rc::Error names the path. So a reader never sees a half-written file under the
// final name, a failed write leaves the previous file (if any) untouched, two writers of one
// path never share a temporary file, and after a power loss the name holds either the previous
// complete file or the new complete one (on file systems that honour fsync).
#pragma once

#include <string>
#include <string_view>

namespace rc::io {

// rc::Error (one line, naming the path) unless write_file_atomic could write `path` (rules above).
void check_output_path(const std::string& path);

void write_file_atomic(const std::string& path, std::string_view bytes);

// True for the names that mean standard output ("-", "/dev/stdout"): a command then reports on stderr.
bool is_standard_output(const std::string& path);

// Removes the temporary files of write_file_atomic(path) that a killed writer left next to the
// final target of `path` (NAME.tmp- and 16 hex digits, nothing else). Returns how many.
int remove_stale_temporaries(const std::string& path);

}  // namespace rc::io
