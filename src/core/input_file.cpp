// Checked whole-file reads (see input_file.hpp).
#include "core/input_file.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "core/error.hpp"
#include "core/quote.hpp"

namespace rc::core {

namespace fs = std::filesystem;

void check_input_file(const std::string& path, const std::string& what) {
  if (path.empty()) fail("empty file name, expected " + what);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) fail(shown_path(path) + ": cannot open: no such file (expected " + what + ")");
  if (fs::is_directory(st)) fail(shown_path(path) + ": cannot open: is a folder (expected " + what + ")");
}

void check_output_folder(const std::string& path, const std::string& what) {
  if (path.empty()) fail("empty folder name, expected " + what);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!ec && fs::exists(st) && !fs::is_directory(st)) fail(shown_path(path) + ": exists and is not a folder, expected " + what);
}

std::string read_input_file(const std::string& path, const std::string& what, uint64_t max_bytes) {
  check_input_file(path, what);
  const std::string limit = std::to_string(max_bytes) + " bytes";
  std::error_code ec;
  const bool regular = fs::is_regular_file(path, ec);
  if (regular) {
    const uintmax_t size = fs::file_size(path, ec);
    if (ec) fail(shown_path(path) + ": cannot determine the size of " + what + " (" + ec.message() + ")");
    if (size > max_bytes) fail(shown_path(path) + ": " + std::to_string(size) + " bytes, larger than the limit of " + limit + " for " + what);
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(shown_path(path) + ": cannot open " + what + " for reading");
  // Read in pieces: a regular file may change size between the check and the read, and a device
  // or pipe has no size at all; either way the limit holds.
  std::string text;
  constexpr size_t kPiece = size_t{1} << 20;
  for (;;) {
    const size_t old = text.size();
    const size_t want = static_cast<size_t>(std::min<uint64_t>(kPiece, max_bytes + 1 - old));
    text.resize(old + want);
    in.read(text.data() + old, static_cast<std::streamsize>(want));
    const auto got = static_cast<size_t>(in.gcount());
    text.resize(old + got);
    if (text.size() > max_bytes) fail(shown_path(path) + ": larger than the limit of " + limit + " for " + what);
    if (got < want) break;
  }
  if (in.bad()) fail(shown_path(path) + ": read error in " + what);
  return text;
}

}  // namespace rc::core
