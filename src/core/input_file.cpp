// Checked whole-file reads (see input_file.hpp). POSIX open/fstat/read: the file is opened with
// O_NONBLOCK so that a FIFO without a writer cannot hang the open, its type and size are taken
// from the open descriptor (no window between the check and the read), and nothing beyond the
// limit is read.
#include "core/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "core/error.hpp"
#include "core/quote.hpp"

namespace rc::core {
namespace {

// What a file that is neither a regular file nor a folder is, for messages.
const char* kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The one-line reason an open or stat of an input failed.
[[noreturn]] void fail_open(const std::string& path, const std::string& what, int err) {
  std::string why;
  if (err == ENOENT) why = "no such file";
  else if (err == ELOOP) why = "too many levels of symbolic links (a symlink loop)";
  else why = std::strerror(err);
  fail(shown_path(path) + ": cannot open: " + why + " (expected " + what + ")");
}

// A regular file, or an rc::Error naming what it is instead.
void require_regular(const std::string& path, const std::string& what, mode_t mode) {
  if (S_ISDIR(mode)) fail(shown_path(path) + ": cannot open: is a folder (expected " + what + ")");
  if (!S_ISREG(mode)) fail(shown_path(path) + ": cannot open: is " + kind_of(mode) + ", expected " + what + " (a regular file)");
}

// An open descriptor, closed on every exit.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

// A read-only descriptor that a FIFO without a writer cannot block, or -1 (errno set).
int open_nonblocking(const std::string& path) { return ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY); }

// ::read, retried when a signal interrupts it before any byte arrives.
ssize_t read_retrying(int fd, char* into, size_t n) {
  for (;;) {
    const ssize_t got = ::read(fd, into, n);
    if (got >= 0 || errno != EINTR) return got;
  }
}

// Opens without blocking and checks the type on the descriptor itself; the descriptor is left in
// blocking mode for the reads.
void open_regular(const std::string& path, const std::string& what, Fd* f, struct stat* st) {
  if (path.empty()) fail("empty file name, expected " + what);
  f->fd = open_nonblocking(path);
  if (f->fd < 0) {
    const int err = errno;
    // A socket cannot be opened at all (ENXIO): name what it is rather than the errno.
    if (::stat(path.c_str(), st) == 0) require_regular(path, what, st->st_mode);
    fail_open(path, what, err);
  }
  if (::fstat(f->fd, st) != 0) fail_open(path, what, errno);
  require_regular(path, what, st->st_mode);
  const int flags = ::fcntl(f->fd, F_GETFL);
  if (flags < 0 || ::fcntl(f->fd, F_SETFL, flags & ~O_NONBLOCK) != 0) fail_open(path, what, errno);
}

}  // namespace

void check_input_file(const std::string& path, const std::string& what) {
  if (path.empty()) fail("empty file name, expected " + what);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) fail_open(path, what, errno);  // stat never blocks, not even on a FIFO
  require_regular(path, what, st.st_mode);
}

void check_output_folder(const std::string& path, const std::string& what) {
  if (path.empty()) fail("empty folder name, expected " + what);
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISDIR(st.st_mode)) fail(shown_path(path) + ": exists and is not a folder, expected " + what);
}

std::string read_input_file(const std::string& path, const std::string& what, uint64_t max_bytes) {
  Fd f;
  struct stat st {};
  open_regular(path, what, &f, &st);
  const std::string limit = std::to_string(max_bytes) + " bytes";
  const uint64_t size = static_cast<uint64_t>(st.st_size);
  if (size > max_bytes) fail(shown_path(path) + ": " + std::to_string(size) + " bytes, larger than the limit of " + limit + " for " + what);
  // Read in pieces up to one byte past the limit: the file may grow between fstat and the read.
  std::string text;
  constexpr size_t kPiece = size_t{1} << 20;
  for (;;) {
    const size_t old = text.size();
    const size_t want = static_cast<size_t>(std::min<uint64_t>(kPiece, max_bytes + 1 - old));
    text.resize(old + want);
    const ssize_t got = read_retrying(f.fd, text.data() + old, want);
    if (got < 0) fail(shown_path(path) + ": read error in " + what + " (" + std::strerror(errno) + ")");
    text.resize(old + static_cast<size_t>(got));
    if (text.size() > max_bytes) fail(shown_path(path) + ": larger than the limit of " + limit + " for " + what);
    if (got == 0) break;
  }
  return text;
}

std::string read_input_head(const std::string& path, size_t n) {
  Fd f;
  f.fd = path.empty() ? -1 : open_nonblocking(path);
  struct stat st {};
  if (f.fd < 0 || ::fstat(f.fd, &st) != 0 || !S_ISREG(st.st_mode)) return {};
  std::string head(n, '\0');
  size_t have = 0;
  while (have < n) {
    const ssize_t got = read_retrying(f.fd, head.data() + have, n - have);
    if (got <= 0) break;
    have += static_cast<size_t>(got);
  }
  head.resize(have);
  return head;
}

}  // namespace rc::core
