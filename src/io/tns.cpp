// tns v1 reader and writer (format: docs/tns.md; contract: tns.hpp).
//
// The reader loads the whole file into one buffer and walks it with a cursor that counts lines,
// parsing numbers in place with std::from_chars (no stream extraction per token), so a 16 MB
// bundle parses in a fraction of a second. Every malformed input becomes an rc::Error naming the
// file, the line and what was expected. The writer prints f32 with %.9g (exact round trip) and
// writes through io::write_file_atomic.
#include "io/tns.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/quote.hpp"
#include "io/atomic_file.hpp"

namespace rc::io {

using core::Bundle;
using core::IntTensor;
using core::Shape;
using core::Tensor;
using core::shape_str;

namespace {

constexpr int kMaxNdim = 64;

inline bool is_space(char ch) {
  return ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == '\v' || ch == '\f';
}

// A cursor over the text after line 1. Comment lines (first non-blank character '#') are
// skipped and collected; tokens are maximal runs of non-blank characters.
class Cursor {
 public:
  Cursor(const char* begin, const char* end, int64_t line, const std::string& source,
         std::vector<std::string>* comments)
      : p_(begin), end_(end), line_(line), source_(source), comments_(comments) {}

  // Moves to the next token; returns false at the end of the text.
  bool skip_to_token() {
    for (;;) {
      while (p_ < end_ && is_space(*p_) && *p_ != '\n') ++p_;
      if (p_ >= end_) return false;
      if (*p_ == '\n') {
        ++p_;
        ++line_;
        at_line_start_ = true;
        continue;
      }
      if (*p_ == '#' && at_line_start_) {
        const char* q = p_ + 1;
        while (q < end_ && *q != '\n') ++q;
        std::string text(p_ + 1, q);
        if (!text.empty() && text.back() == '\r') text.pop_back();
        if (!text.empty() && text.front() == ' ') text.erase(0, 1);
        if (comments_) comments_->push_back(std::move(text));
        p_ = q;
        continue;
      }
      return true;
    }
  }

  static std::string describe(const std::string& what) { return what; }
  template <typename F>
  static std::string describe(const F& what) { return what(); }

  // The next token as [begin, end); fails with `what` as the expectation at the end of the text.
  std::pair<const char*, const char*> token(const std::string& what) { return token_lazy(what); }
  template <typename What>
  std::pair<const char*, const char*> token_lazy(const What& what) {
    if (!skip_to_token()) error("unexpected end of file, expected " + describe(what));
    const char* b = p_;
    while (p_ < end_ && !is_space(*p_)) ++p_;
    at_line_start_ = false;
    token_line_ = line_;
    return {b, p_};
  }

  // One token as a T (std::from_chars: a leading '+' is allowed, nothing after the number).
  template <typename T, typename What>
  T number(const What& what, const char* out_of_range) {
    auto [b, e] = token_lazy(what);
    const char* s = (b < e && *b == '+') ? b + 1 : b;
    T v{};
    const auto r = std::from_chars(s, e, v);
    if (r.ec == std::errc::result_out_of_range) error(describe(what) + out_of_range + core::quote_untrusted(std::string_view(b, size_t(e - b))));
    if (r.ec != std::errc() || r.ptr != e || s == e) error("expected " + describe(what) + ", found " + core::quote_untrusted(std::string_view(b, size_t(e - b))));
    return v;
  }

  // Number parsers. `what` describes the expected token for the error message; it is a
  // callable so the hot value loop builds no strings unless something is wrong.
  template <typename What>
  int64_t integer(const What& what) { return number<int64_t>(what, " out of the int64 range: "); }
  template <typename What>
  float real(const What& what) { return number<float>(what, " is outside the float32 range: "); }

  // Upper bound on the tokens left: each needs a character and a separator.
  int64_t max_tokens_left() const { return (end_ - p_ + 1) / 2; }

  [[noreturn]] void error(const std::string& message) const {
    fail(source_ + ":" + std::to_string(token_line_ ? token_line_ : line_) + ": " + message);
  }
  void mark_line() { token_line_ = 0; }

 private:
  const char* p_;
  const char* end_;
  int64_t line_;
  int64_t token_line_ = 0;
  bool at_line_start_ = true;
  const std::string& source_;
  std::vector<std::string>* comments_;
};

void format_f32(std::string& out, float v) {
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  out.append(buf, static_cast<size_t>(n));
}

void format_i64(std::string& out, int64_t v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

template <typename T, typename Fmt>
void format_entry(std::string& out, const std::string& name, const char* dtype, const T& t, Fmt fmt) {
  out += name;
  out += ' ';
  out += dtype;
  out += ' ';
  out += std::to_string(t.shape().size());
  for (const int64_t d : t.shape()) {
    out += ' ';
    out += std::to_string(d);
  }
  out += '\n';
  const int64_t n = t.numel();
  for (int64_t i = 0; i < n; ++i) {
    fmt(out, t.data()[i]);
    out += ((i % 8) == 7 || i + 1 == n) ? '\n' : ' ';
  }
}

}  // namespace

Bundle parse_tns(const std::string& text, const std::string& source_name) {
  Bundle bundle;
  bundle.source = source_name;
  const char* begin = text.data();
  const char* end = begin + text.size();

  // Line 1: exactly "tns 1" (trailing blanks and a CR tolerated).
  const char* eol = begin;
  while (eol < end && *eol != '\n') ++eol;
  std::string first(begin, eol);
  while (!first.empty() && is_space(first.back())) first.pop_back();
  if (first != "tns 1") {
    if (first.rfind("tns ", 0) == 0) {
      fail(source_name + ":1: unsupported tns version " + core::quote_untrusted(first.substr(4)) + " (this reader knows version 1)");
    }
    fail(source_name + ":1: expected the first line to be \"tns 1\", found " + core::quote_untrusted(first));
  }
  Cursor cur(eol < end ? eol + 1 : end, end, 2, source_name, &bundle.comments);

  while (cur.skip_to_token()) {
    auto [nb, ne] = cur.token("a tensor name");
    const std::string name(nb, ne);
    if (!core::Bundle::valid_name(name)) cur.error("expected a tensor name ([A-Za-z0-9_.:/-]+, at most " + std::to_string(core::Bundle::kMaxNameBytes) +
                " characters), found " + core::quote_untrusted(name));
    // A valid name can still be 4096 bytes long: messages show its start.
    const std::string shown = core::quote_untrusted(name, 80);
    if (bundle.has(name)) cur.error("duplicate tensor name " + shown);
    auto [db, de] = cur.token("a dtype (f32 or i64) for " + shown);
    const std::string dtype(db, de);
    if (dtype != "f32" && dtype != "i64") {
      cur.error("unknown dtype " + core::quote_untrusted(dtype) + " for " + shown + " (expected f32 or i64)");
    }
    const int64_t ndim = cur.integer("the number of dimensions of " + shown);
    if (ndim < 0 || ndim > kMaxNdim) {
      cur.error(shown + ": number of dimensions must be in [0, " + std::to_string(kMaxNdim) + "], got " +
                std::to_string(ndim));
    }
    Shape shape;
    int64_t nonzero = 1;
    bool overflow = false, has_zero = false;
    for (int64_t d = 0; d < ndim; ++d) {
      const int64_t dim = cur.integer("dimension " + std::to_string(d) + " of " + shown);
      if (dim < 0) cur.error(shown + ": dimension " + std::to_string(d) + " is negative (" + std::to_string(dim) + ")");
      shape.push_back(dim);
      // The product of the non-zero dimensions must fit in int64 even when another dimension is
      // 0: the tensor computes its size left to right ([2^40, 2^40, 0] would overflow first).
      if (dim != 0 && nonzero > std::numeric_limits<int64_t>::max() / dim) overflow = true;
      else if (dim != 0) nonzero *= dim;
      else has_zero = true;
    }
    const int64_t count = has_zero ? 0 : nonzero;
    // Refuse absurd sizes before allocating: the file cannot hold more values than tokens left.
    if (overflow || count > cur.max_tokens_left()) {
      cur.error(shown + " declares shape " + shape_str(shape) + " but the file cannot hold that many values"
                " (truncated file or corrupt header)");
    }
    int64_t i = 0;
    auto what = [&] {
      return "a value of " + shown + " " + shape_str(shape) + " (value " + std::to_string(i) + " of " +
             std::to_string(count) + ")";
    };
    if (dtype == "f32") {
      Tensor values(shape);
      for (i = 0; i < count; ++i) values[i] = cur.real(what);
      bundle.set(name, std::move(values));
    } else {
      IntTensor values(shape);
      for (i = 0; i < count; ++i) values[i] = cur.integer(what);
      bundle.set(name, std::move(values));
    }
    cur.mark_line();
  }
  return bundle;
}

Bundle read_tns(const std::string& path) {
  return parse_tns(core::read_input_file(path, "a tns file"), core::shown_path(path));
}

std::string format_tns(const Bundle& bundle) {
  std::string out = "tns 1\n";
  for (const std::string& c : bundle.comments) {
    if (c.find('\n') != std::string::npos || c.find('\r') != std::string::npos) {
      fail("format_tns: a comment must be a single line");
    }
    out += c.empty() ? "#\n" : "# " + c + "\n";
  }
  for (const std::string& name : bundle.names()) {
    const Bundle::Entry& e = bundle.entry(name);
    if (const Tensor* t = std::get_if<Tensor>(&e)) {
      format_entry(out, name, "f32", *t, format_f32);
    } else if (const IntTensor* i = std::get_if<IntTensor>(&e)) {
      format_entry(out, name, "i64", *i, format_i64);
    } else {
      fail("format_tns: entry " + core::quote_untrusted(name, 80) + " is " + core::entry_type_name(bundle.type(name)) +
           "; a tns file holds f32 and i64 tensors only");
    }
  }
  return out;
}

void write_tns(const std::string& path, const Bundle& bundle) { write_file_atomic(path, format_tns(bundle)); }

}  // namespace rc::io
