// .npz writer and reader (format: docs/npz.md; contract: npz.hpp). Every multi-byte field is
// assembled from bytes with shifts, so the files are little-endian on any host.
#include "io/npz.hpp"

#include <cstdint>
#include <cstring>
#include <limits>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/quote.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/little_endian.hpp"

namespace rc::io {

namespace {

constexpr char kNpyMagic[6] = {'\x93', 'N', 'U', 'M', 'P', 'Y'};
constexpr size_t kNpyAlign = 64;
constexpr int kMaxNdim = 64;
constexpr uint32_t kLocalSig = 0x04034b50u, kCentralSig = 0x02014b50u, kEndSig = 0x06054b50u;
constexpr size_t kLocalBytes = 30, kCentralBytes = 46, kEndBytes = 22;
constexpr uint16_t kZipVersion = 20;     // 2.0: what a reader needs for stored entries in folders
constexpr uint16_t kDosDate1980 = 0x21;  // 1980-01-01, the earliest MS-DOS date (time 00:00)

uint64_t get_le(const std::string& b, size_t at, int bytes) {
  return load_le(reinterpret_cast<const unsigned char*>(b.data()) + at, bytes);
}

uint32_t crc_of(const std::string& b, size_t at, size_t n) {
  return crc32(reinterpret_cast<const uint8_t*>(b.data()) + at, n);
}

// Python's repr of the shape tuple: (), (3,), (2, 3).
std::string shape_tuple(const core::Shape& shape) {
  std::string s = "(";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  if (shape.size() == 1) s += ",";
  return s + ")";
}

}  // namespace

std::string format_npy(const core::Bundle::Entry& entry, const std::string& name) {
  const bool f32 = std::holds_alternative<core::Tensor>(entry);
  if (!f32 && !std::holds_alternative<core::IntTensor>(entry))
    fail("npz: entry " + name + " is a u64 array or a text; an .npz holds float32 and int64 arrays only");
  const core::Shape& shape = f32 ? std::get<core::Tensor>(entry).shape() : std::get<core::IntTensor>(entry).shape();
  std::string header = std::string("{'descr': '") + (f32 ? "<f4" : "<i8") + "', 'fortran_order': False, 'shape': " +
                       shape_tuple(shape) + ", }";
  const size_t prefix = sizeof kNpyMagic + 2 + 2;  // magic, version 1.0, header length
  header.append((kNpyAlign - (prefix + header.size() + 1) % kNpyAlign) % kNpyAlign, ' ');
  header += '\n';
  if (header.size() > 0xFFFFu) fail("npz: entry " + name + ": shape too long for a version 1.0 .npy header");
  std::string out(kNpyMagic, sizeof kNpyMagic);
  out += '\x01';
  out += '\x00';
  append_le(out, header.size(), 2);
  out += header;
  if (f32) {
    const core::Tensor& t = std::get<core::Tensor>(entry);
    out.reserve(out.size() + 4 * static_cast<size_t>(t.numel()));
    for (int64_t i = 0; i < t.numel(); ++i) {
      uint32_t bits;
      std::memcpy(&bits, t.data() + i, 4);
      append_le(out, bits, 4);
    }
  } else {
    const core::IntTensor& t = std::get<core::IntTensor>(entry);
    out.reserve(out.size() + 8 * static_cast<size_t>(t.numel()));
    for (int64_t i = 0; i < t.numel(); ++i) append_le(out, static_cast<uint64_t>(t[i]), 8);
  }
  return out;
}

std::string format_npz(const core::Bundle& bundle) {
  std::string out, central;
  const auto& names = bundle.names();
  if (names.size() > 0xFFFFu) fail("npz: more than 65535 entries need zip64, which this writer does not write");
  for (const std::string& name : names) {
    const std::string npy = format_npy(bundle.entry(name), name);
    const std::string file = name + ".npy";
    if (out.size() + kLocalBytes + file.size() + npy.size() > 0xFFFFFFFFu)
      fail("npz: the archive would exceed 4 GiB, which needs zip64 (not written)");
    const uint32_t crc = crc_of(npy, 0, npy.size());
    const uint64_t offset = out.size();
    // Local file header, then the entry's bytes as they are (method 0: stored).
    append_le(out, kLocalSig, 4);
    append_le(out, kZipVersion, 2);
    append_le(out, 0, 2);  // flags
    append_le(out, 0, 2);  // method: stored
    append_le(out, 0, 2);  // time
    append_le(out, kDosDate1980, 2);
    append_le(out, crc, 4);
    append_le(out, npy.size(), 4);
    append_le(out, npy.size(), 4);
    append_le(out, file.size(), 2);
    append_le(out, 0, 2);  // extra field length
    out += file;
    out += npy;
    // Its central directory record.
    append_le(central, kCentralSig, 4);
    append_le(central, kZipVersion, 2);  // made by (MS-DOS attributes)
    append_le(central, kZipVersion, 2);  // needed
    append_le(central, 0, 2);
    append_le(central, 0, 2);
    append_le(central, 0, 2);
    append_le(central, kDosDate1980, 2);
    append_le(central, crc, 4);
    append_le(central, npy.size(), 4);
    append_le(central, npy.size(), 4);
    append_le(central, file.size(), 2);
    append_le(central, 0, 2);  // extra
    append_le(central, 0, 2);  // comment
    append_le(central, 0, 2);  // disk
    append_le(central, 0, 2);  // internal attributes
    append_le(central, 0, 4);  // external attributes
    append_le(central, offset, 4);
    central += file;
  }
  if (out.size() + central.size() > 0xFFFFFFFFu) fail("npz: the archive would exceed 4 GiB, which needs zip64 (not written)");
  const uint64_t central_at = out.size();
  out += central;
  append_le(out, kEndSig, 4);
  append_le(out, 0, 2);  // this disk
  append_le(out, 0, 2);  // disk of the central directory
  append_le(out, names.size(), 2);
  append_le(out, names.size(), 2);
  append_le(out, central.size(), 4);
  append_le(out, central_at, 4);
  append_le(out, 0, 2);  // archive comment length
  return out;
}

void write_npz(const std::string& path, const core::Bundle& bundle) { write_file_atomic(path, format_npz(bundle)); }

namespace {

// The .npy header dict, a Python literal: {'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }
struct NpyHeader {
  std::string descr;
  bool fortran_order = false;
  core::Shape shape;
};

class HeaderParser {
 public:
  HeaderParser(const std::string& text, const std::string& where) : s_(text), where_(where) {}

  NpyHeader parse() {
    NpyHeader h;
    bool seen_descr = false, seen_order = false, seen_shape = false;
    expect('{');
    while (!peek('}')) {
      const std::string key = string_literal();
      expect(':');
      if (key == "descr" && !seen_descr) {
        h.descr = string_literal();
        seen_descr = true;
      } else if (key == "fortran_order" && !seen_order) {
        h.fortran_order = boolean();
        seen_order = true;
      } else if (key == "shape" && !seen_shape) {
        h.shape = tuple();
        seen_shape = true;
      } else {
        bad("the keys 'descr', 'fortran_order' and 'shape' once each, not " + core::quote_untrusted(key));
      }
      if (!peek('}')) expect(',');
    }
    expect('}');
    skip_blanks();
    if (i_ != s_.size()) bad("the header to end after its dict");
    if (!seen_descr || !seen_order || !seen_shape) bad("the keys 'descr', 'fortran_order' and 'shape'");
    return h;
  }

 private:
  [[noreturn]] void bad(const std::string& expected) const {
    fail(where_ + ": .npy header " + core::quote_untrusted(s_) + ": expected " + expected);
  }
  void skip_blanks() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  bool peek(char c) {
    skip_blanks();
    return i_ < s_.size() && s_[i_] == c;
  }
  void expect(char c) {
    if (!peek(c)) bad(std::string("'") + c + "' at character " + std::to_string(i_));
    ++i_;
  }
  std::string string_literal() {
    skip_blanks();
    if (i_ >= s_.size() || (s_[i_] != '\'' && s_[i_] != '"')) bad("a quoted string at character " + std::to_string(i_));
    const char q = s_[i_++];
    const size_t end = s_.find(q, i_);
    if (end == std::string::npos) bad("a closing quote");
    std::string v = s_.substr(i_, end - i_);
    i_ = end + 1;
    return v;
  }
  bool boolean() {
    skip_blanks();
    if (s_.compare(i_, 4, "True") == 0) return i_ += 4, true;
    if (s_.compare(i_, 5, "False") == 0) return i_ += 5, false;
    bad("True or False for 'fortran_order'");
  }
  core::Shape tuple() {
    core::Shape shape;
    expect('(');
    while (!peek(')')) {
      size_t start = i_;
      int64_t v = 0;
      while (i_ < s_.size() && s_[i_] >= '0' && s_[i_] <= '9') {
        if (v > (std::numeric_limits<int64_t>::max() - 9) / 10) bad("a dimension below 2^63");
        v = v * 10 + (s_[i_++] - '0');
      }
      if (i_ == start) bad("a non-negative integer dimension at character " + std::to_string(i_));
      if (static_cast<int>(shape.size()) == kMaxNdim) bad("at most 64 dimensions");
      shape.push_back(v);
      if (!peek(')')) expect(',');
    }
    expect(')');
    return shape;
  }

  const std::string& s_;
  const std::string& where_;
  size_t i_ = 0;
};

// One .npy file (bytes [at, at + n) of the archive) as a Bundle entry.
core::Bundle::Entry parse_npy(const std::string& b, size_t at, size_t n, const std::string& where) {
  if (n < 10 || std::memcmp(b.data() + at, kNpyMagic, sizeof kNpyMagic) != 0)
    fail(where + ": not a .npy file (it does not start with the magic \\x93NUMPY)");
  const int major = static_cast<unsigned char>(b[at + 6]), minor = static_cast<unsigned char>(b[at + 7]);
  if (major < 1 || major > 3 || minor != 0)
    fail(where + ": .npy format version " + std::to_string(major) + "." + std::to_string(minor) + ", expected 1.0, 2.0 or 3.0");
  const size_t len_bytes = major == 1 ? 2 : 4;
  if (n < 8 + len_bytes) fail(where + ": truncated .npy header");
  const uint64_t header_len = get_le(b, at + 8, static_cast<int>(len_bytes));
  const size_t prefix = 8 + len_bytes;
  if (header_len > n - prefix)
    fail(where + ": .npy header length " + std::to_string(header_len) + " exceeds the entry's " + std::to_string(n - prefix) + " bytes");
  const NpyHeader h = HeaderParser(b.substr(at + prefix, static_cast<size_t>(header_len)), where).parse();
  const bool f32 = h.descr == "<f4";
  if (!f32 && h.descr != "<i8")
    fail(where + ": dtype " + core::quote_untrusted(h.descr) + ", expected '<f4' (float32) or '<i8' (int64), little-endian");
  const size_t data_at = prefix + static_cast<size_t>(header_len), data_bytes = n - data_at;
  const uint64_t item = f32 ? 4 : 8;
  uint64_t numel = 1;
  for (int64_t d : h.shape) {
    if (d != 0 && numel > data_bytes / item / static_cast<uint64_t>(d)) numel = std::numeric_limits<uint64_t>::max();
    else numel *= static_cast<uint64_t>(d);
  }
  if (numel == std::numeric_limits<uint64_t>::max() || numel * item != data_bytes)
    fail(where + ": shape " + core::shape_str(h.shape) + " of " + h.descr + " does not match the " + std::to_string(data_bytes) +
         " data bytes after the header");
  if (h.fortran_order && h.shape.size() > 1)
    fail(where + ": fortran_order True (column-major); expected C order (numpy.ascontiguousarray before saving)");
  const size_t count = static_cast<size_t>(numel);
  const size_t p = at + data_at;
  if (f32) {
    core::Tensor t = core::Tensor::uninit(h.shape);
    for (size_t i = 0; i < count; ++i) {
      const uint32_t bits = static_cast<uint32_t>(get_le(b, p + 4 * i, 4));
      std::memcpy(t.data() + i, &bits, 4);
    }
    return t;
  }
  core::IntTensor t(h.shape);
  for (size_t i = 0; i < count; ++i) t[static_cast<int64_t>(i)] = static_cast<int64_t>(get_le(b, p + 8 * i, 8));
  return t;
}

}  // namespace

core::Bundle parse_npz(const std::string& b, const std::string& source) {
  // The end-of-central-directory record: the last 22 bytes, or earlier if the archive has a comment.
  if (b.size() < kEndBytes) fail(source + ": not an .npz (zip) file: only " + std::to_string(b.size()) + " bytes");
  size_t end = b.size() - kEndBytes;
  for (;;) {
    if (get_le(b, end, 4) == kEndSig && end + kEndBytes + get_le(b, end + 20, 2) == b.size()) break;
    if (end == 0 || b.size() - end > kEndBytes + 0xFFFFu)
      fail(source + ": not an .npz (zip) file: no end-of-central-directory record");
    --end;
  }
  const uint64_t entries = get_le(b, end + 10, 2), cd_size = get_le(b, end + 12, 4), cd_at = get_le(b, end + 16, 4);
  if (get_le(b, end + 4, 2) != 0 || get_le(b, end + 6, 2) != 0 || get_le(b, end + 8, 2) != entries)
    fail(source + ": a multi-part zip archive; expected one file");
  if (entries == 0xFFFFu || cd_at == 0xFFFFFFFFu) fail(source + ": a zip64 archive; this reader reads plain zip archives (below 4 GiB)");
  if (cd_at > end || cd_size > end - cd_at)
    fail(source + ": the zip central directory (" + std::to_string(cd_size) + " bytes at " + std::to_string(cd_at) +
         ") lies outside the file");
  core::Bundle out;
  out.source = source;
  size_t c = static_cast<size_t>(cd_at);
  const size_t cd_end = static_cast<size_t>(cd_at + cd_size);
  for (uint64_t e = 0; e < entries; ++e) {
    const std::string rec = source + ": zip central directory record " + std::to_string(e);
    if (cd_end - c < kCentralBytes || get_le(b, c, 4) != kCentralSig) fail(rec + ": missing or truncated");
    const uint64_t flags = get_le(b, c + 8, 2), method = get_le(b, c + 10, 2), crc = get_le(b, c + 16, 4);
    const uint64_t csize = get_le(b, c + 20, 4), usize = get_le(b, c + 24, 4);
    const size_t nlen = static_cast<size_t>(get_le(b, c + 28, 2)), skip = static_cast<size_t>(get_le(b, c + 30, 2) + get_le(b, c + 32, 2));
    const uint64_t local = get_le(b, c + 42, 4);
    if (cd_end - c - kCentralBytes < nlen + skip) fail(rec + ": truncated");
    const std::string file = b.substr(c + kCentralBytes, nlen);
    c += kCentralBytes + nlen + skip;
    const std::string where = source + ": entry " + core::quote_untrusted(file);
    if (flags & 1u) fail(where + ": encrypted; expected a plain entry");
    if (method != 0)
      fail(where + ": compressed (zip method " + std::to_string(method) + "); this reader reads stored entries (numpy.savez, "
           "not savez_compressed)");
    if (csize != usize) fail(where + ": stored, but its compressed and uncompressed sizes differ");
    if (local > cd_at || cd_at - local < kLocalBytes || get_le(b, static_cast<size_t>(local), 4) != kLocalSig)
      fail(where + ": no local file header at offset " + std::to_string(local));
    const size_t at = static_cast<size_t>(local) + kLocalBytes + static_cast<size_t>(get_le(b, local + 26, 2) + get_le(b, local + 28, 2));
    if (at > cd_at || usize > cd_at - at)
      fail(where + ": its " + std::to_string(usize) + " bytes at offset " + std::to_string(at) + " run past the entries' area");
    if (crc_of(b, at, static_cast<size_t>(usize)) != crc) fail(where + ": CRC-32 mismatch (corrupted archive)");
    if (file.size() < 5 || file.compare(file.size() - 4, 4, ".npy") != 0) fail(where + ": not a .npy file; expected NAME.npy");
    const std::string name = file.substr(0, file.size() - 4);
    if (!core::Bundle::valid_name(name)) fail(where + ": the array name is not made of A-Z a-z 0-9 _ . : / -");
    if (out.has(name)) fail(where + ": a second entry of that name");
    core::Bundle::Entry entry = parse_npy(b, at, static_cast<size_t>(usize), where);
    if (std::holds_alternative<core::Tensor>(entry)) out.set(name, std::move(std::get<core::Tensor>(entry)));
    else out.set(name, std::move(std::get<core::IntTensor>(entry)));
  }
  return out;
}

core::Bundle read_npz(const std::string& path) {
  return parse_npz(core::read_input_file(path, "an .npz file"), core::shown_path(path));
}

}  // namespace rc::io
