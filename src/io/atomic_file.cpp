// Atomic whole-file writes through a uniquely named temporary file, and the rule for what an
// output name may be (contract: atomic_file.hpp). POSIX calls: fsync has no standard C++ form.
#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <system_error>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "core/rng.hpp"

namespace rc::io {
namespace {

namespace fs = std::filesystem;

constexpr size_t kNameMax = 255;      // NAME_MAX of Linux, the BSDs and macOS file systems
constexpr int kMaxLinks = 40;         // Linux's limit on links followed in one lookup
constexpr size_t kSuffixBytes = 21;   // ".tmp-" + 16 hex digits

enum class Sink { File, Device, Stdout };

struct Target {
  Sink sink = Sink::File;
  std::string path;  // the file or device written (the last link's target)
};

std::string says(const std::string& path) { return core::shown_path(path) + ": "; }

const char* kAllowed = "an output is a regular file (new or replaced), a character device such as /dev/null, or - / /dev/stdout";

// Follows links to what `path` finally names and applies the rules of atomic_file.hpp.
Target resolve(const std::string& path) {
  if (is_standard_output(path)) return {Sink::Stdout, path};
  if (path.empty()) rc::fail("empty output file name");
  std::string at = path;
  for (int hop = 0; hop <= kMaxLinks; ++hop) {
    struct stat st;
    if (::lstat(at.c_str(), &st) != 0) {
      const int err = errno;
      if (err != ENOENT) rc::fail(says(path) + "cannot be an output: " + std::strerror(err));
      const fs::path parent = fs::path(at).parent_path();
      struct stat dir;
      if (!parent.empty() && (::stat(parent.c_str(), &dir) != 0 || !S_ISDIR(dir.st_mode)))
        rc::fail(says(path) + "cannot be written: the folder " + core::shown_path(parent.string()) + " does not exist");
      return {Sink::File, at};
    }
    if (S_ISLNK(st.st_mode)) {
      std::error_code ec;
      const fs::path link = fs::read_symlink(at, ec);
      if (ec) rc::fail(says(path) + "cannot read the symbolic link: " + ec.message());
      at = link.is_absolute() ? link.string() : (fs::path(at).parent_path() / link).string();
      continue;
    }
    if (S_ISREG(st.st_mode)) return {Sink::File, at};
    if (S_ISCHR(st.st_mode)) return {Sink::Device, at};
    const char* what = S_ISDIR(st.st_mode) ? "a folder" : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                     : S_ISSOCK(st.st_mode) ? "a socket" : S_ISBLK(st.st_mode) ? "a block device" : "not a regular file";
    rc::fail(says(path) + "is " + std::string(what) + (at == path ? "" : " (through symbolic links)") + "; " + kAllowed);
  }
  rc::fail(says(path) + "a loop of symbolic links (more than " + std::to_string(kMaxLinks) + " followed)");
}

// 64 bits from a random seed drawn once per process plus a counter: unique within this process
// by the counter, across processes with overwhelming probability; the exclusive create below
// turns the rare collision into a retry.
std::string random_suffix() {
  static const uint64_t seed = [] {
    std::random_device rd;
    return (static_cast<uint64_t>(rd()) << 32) ^ rd();
  }();
  static std::atomic<uint64_t> counter{0};
  // splitmix64 over seed + counter steps: the finaliser spreads the counter's bits
  const uint64_t x = core::splitmix64_first(seed + 0x9E3779B97F4A7C15ull * counter.fetch_add(1));
  char suffix[24];
  std::snprintf(suffix, sizeof suffix, "%016llx", static_cast<unsigned long long>(x));
  return suffix;
}

// NAME.tmp- for the file `target`, NAME cut so that a 16-digit suffix keeps it within kNameMax.
std::string temporary_prefix(const std::string& target) {
  const fs::path p(target);
  std::string name = p.filename().string();
  if (name.size() + kSuffixBytes > kNameMax) name.resize(kNameMax - kSuffixBytes);
  return (p.parent_path() / (name + ".tmp-")).string();
}

bool write_all(int fd, std::string_view bytes) {
  size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

// The folder that holds `file` ("." for a bare name).
fs::path folder_of(const std::string& file) {
  const fs::path dir = fs::path(file).parent_path();
  return dir.empty() ? fs::path(".") : dir;
}

// fsync of the folder holding `file`, so that a rename into it survives a power loss.
void sync_folder_of(const std::string& file) {
  const int fd = ::open(folder_of(file).c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return;  // a folder we may not open (e.g. write-only): the rename itself succeeded
  ::fsync(fd);          // EINVAL on file systems without folder sync: nothing more to do there
  ::close(fd);
}

void write_stdout(const std::string& path, std::string_view bytes) {
  if ((!bytes.empty() && std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size()) || std::fflush(stdout) != 0)
    rc::fail(says(path) + "write error on standard output");
}

void write_device(const Target& t, const std::string& path, std::string_view bytes) {
  const int fd = ::open(t.path.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) rc::fail(says(path) + "cannot open the device for writing: " + std::strerror(errno));
  const bool ok = write_all(fd, bytes);
  const bool closed = ::close(fd) == 0;
  if (!ok || !closed) rc::fail(says(path) + "write error on the device");
}

void write_replacing(const Target& t, const std::string& path, std::string_view bytes) {
  const std::string prefix = temporary_prefix(t.path);
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 8 && fd < 0; ++attempt) {
    tmp = prefix + random_suffix();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);  // never reuse a file
    if (fd < 0 && errno != EEXIST) break;  // not a collision: the folder is the problem
  }
  if (fd < 0)
    rc::fail(says(path) + "cannot create a temporary file next to it for writing: " + std::strerror(errno));
  const bool written = write_all(fd, bytes);
  const bool synced = ::fsync(fd) == 0;
  const bool closed = ::close(fd) == 0;
  if (!written || !synced || !closed) {
    ::unlink(tmp.c_str());
    rc::fail(says(path) + "write error (disk full?); nothing was written");
  }
  if (::rename(tmp.c_str(), t.path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    rc::fail(says(path) + "cannot rename the temporary file into place: " + std::strerror(err));
  }
  sync_folder_of(t.path);
}

}  // namespace

bool is_standard_output(const std::string& path) { return path == "-" || path == "/dev/stdout"; }

void check_output_path(const std::string& path) { resolve(path); }

void write_file_atomic(const std::string& path, std::string_view bytes) {
  const Target t = resolve(path);
  switch (t.sink) {
    case Sink::Stdout: return write_stdout(path, bytes);
    case Sink::Device: return write_device(t, path, bytes);
    case Sink::File: return write_replacing(t, path, bytes);
  }
}

int remove_stale_temporaries(const std::string& path) {
  const Target t = resolve(path);
  if (t.sink != Sink::File) return 0;
  const std::string prefix = fs::path(temporary_prefix(t.path)).filename().string();
  int removed = 0;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder_of(t.path), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() != prefix.size() + 16 || name.compare(0, prefix.size(), prefix) != 0) continue;
    if (name.find_first_not_of("0123456789abcdef", prefix.size()) != std::string::npos) continue;
    std::error_code rm;
    if (entry.is_regular_file(rm) && fs::remove(entry.path(), rm)) ++removed;
  }
  return removed;
}

}  // namespace rc::io
