// Atomic whole-file writes through a uniquely named temporary file (contract: atomic_file.hpp).
#include "io/atomic_file.hpp"

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <system_error>

#include "core/error.hpp"
#include "core/quote.hpp"

namespace rc::io {
namespace {

// 64 bits from a random seed drawn once per process plus a counter: unique within this process
// by the counter, across processes with overwhelming probability; the exclusive create below
// turns the rare collision into a retry.
std::string temporary_name(const std::string& path) {
  static const uint64_t seed = [] {
    std::random_device rd;
    return (static_cast<uint64_t>(rd()) << 32) ^ rd();
  }();
  static std::atomic<uint64_t> counter{0};
  uint64_t x = seed + 0x9E3779B97F4A7C15ull * (counter.fetch_add(1) + 1);
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;  // splitmix64 finaliser: spread the counter's bits
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  x ^= x >> 31;
  char suffix[24];
  std::snprintf(suffix, sizeof suffix, ".tmp-%016llx", static_cast<unsigned long long>(x));
  return path + suffix;
}

void remove_quietly(const std::string& file) {
  std::error_code ignore;
  std::filesystem::remove(file, ignore);
}

}  // namespace

void write_file_atomic(const std::string& path, std::string_view bytes) {
  std::string tmp;
  std::FILE* f = nullptr;
  for (int attempt = 0; attempt < 8 && !f; ++attempt) {
    tmp = temporary_name(path);
    f = std::fopen(tmp.c_str(), "wbx");   // "x": fail if the name exists (C11), never reuse a file
    if (!f && !std::filesystem::exists(tmp)) break;   // not a collision: the directory is the problem
  }
  if (!f) rc::fail(core::shown_path(path) + ": cannot create a temporary file next to it for writing (missing directory or no permission?)");
  const bool written = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
  const bool flushed = std::fflush(f) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!written || !flushed || !closed) {
    remove_quietly(tmp);
    rc::fail(core::shown_path(path) + ": write error (disk full?); nothing was written");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);   // replaces an existing file, also on Windows
  if (ec) {
    remove_quietly(tmp);
    rc::fail(core::shown_path(path) + ": cannot rename the temporary file into place: " + ec.message());
  }
}

}  // namespace rc::io
