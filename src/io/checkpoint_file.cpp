// Binary checkpoint format of a core::Bundle: encoder, decoder with full validation, CRC-32.
// Layout (docs/checkpoint_format.md): 32-byte header, entries, CRC-32 of everything before it.
// Numbers are written little-endian byte by byte, so the file is the same on any host.
#include "io/checkpoint_file.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/input_file.hpp"
#include "core/quote.hpp"
#include "io/atomic_file.hpp"
#include "io/little_endian.hpp"

namespace rc::io {

namespace {

constexpr size_t kHeaderBytes = 32;
constexpr size_t kTrailerBytes = 4;
constexpr int kMaxDims = 8;

class Writer {
 public:
  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) { append_le(out_, v, 2); }
  void u32(uint32_t v) { append_le(out_, v, 4); }
  void u64(uint64_t v) { append_le(out_, v, 8); }
  void bytes(const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    out_.insert(out_.end(), b, b + n);
  }
  void f32_array(const float* v, size_t n) {
    for (size_t i = 0; i < n; ++i) {
      uint32_t bits;
      std::memcpy(&bits, &v[i], 4);
      u32(bits);
    }
  }
  std::vector<uint8_t>& data() { return out_; }

 private:
  std::vector<uint8_t> out_;
};

class Reader {
 public:
  Reader(const std::vector<uint8_t>& b, size_t end, const std::string& source)
      : b_(b), end_(end), source_(source) {}
  // 64-bit on every target: a payload of n x width bytes must not be cut to a 32-bit size_t
  // (armhf) before it is compared with what is left.
  void need(uint64_t n, const char* what) const {
    if (n > static_cast<uint64_t>(end_ - pos_))
      rc::fail(source_ + ": malformed checkpoint: " + what + " at byte " + std::to_string(pos_) +
               " runs past the end of the entries");
  }
  uint8_t u8(const char* what) { need(1, what); return b_[pos_++]; }
  uint16_t u16(const char* what) { return static_cast<uint16_t>(next(2, what)); }
  uint32_t u32(const char* what) { return static_cast<uint32_t>(next(4, what)); }
  uint64_t u64(const char* what) { return next(8, what); }
  size_t pos() const { return pos_; }
  void skip(size_t n) { pos_ += n; }
  uint64_t next(int bytes, const char* what) {
    need(static_cast<uint64_t>(bytes), what);
    const uint64_t v = load_le(b_.data() + pos_, bytes);
    pos_ += static_cast<size_t>(bytes);
    return v;
  }
  const uint8_t* here() const { return b_.data() + pos_; }

 private:
  const std::vector<uint8_t>& b_;
  size_t end_;
  size_t pos_ = 0;
  const std::string& source_;
};

std::array<uint32_t, 256> make_crc_table() {
  std::array<uint32_t, 256> t{};
  for (uint32_t i = 0; i < 256; ++i) {
    uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? (0xEDB88320u ^ (c >> 1)) : (c >> 1);
    t[i] = c;
  }
  return t;
}

uint64_t checked_numel(const core::Shape& shape, const std::string& where) {
  uint64_t n = 1;
  for (int64_t d : shape) {
    if (d < 0) rc::fail(where + ": negative dimension in shape " + core::shape_str(shape));
    if (d != 0 && n > (uint64_t{1} << 40) / static_cast<uint64_t>(d))
      rc::fail(where + ": implausibly large shape " + core::shape_str(shape));
    n *= static_cast<uint64_t>(d);
  }
  return n;
}

}  // namespace

// ---- CRC ------------------------------------------------------------------------------------

uint32_t crc32(const uint8_t* data, size_t n, uint32_t crc) {
  static const std::array<uint32_t, 256> table = make_crc_table();
  uint32_t c = crc ^ 0xFFFFFFFFu;
  for (size_t i = 0; i < n; ++i) c = table[(c ^ data[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// ---- encode ---------------------------------------------------------------------------------

std::vector<uint8_t> encode_checkpoint(const core::Bundle& file) {
  if (!file.comments.empty()) rc::fail(file.source + ": a checkpoint stores no comments; use a text entry");
  Writer w;
  w.bytes(kCheckpointMagic, 8);
  w.u32(kCheckpointVersion);
  w.u32(kByteOrderMark);
  w.u64(0);  // total size, patched below
  w.u64(file.names().size());
  for (const auto& name : file.names()) {
    const core::EntryType t = file.type(name);
    w.u32(static_cast<uint32_t>(name.size()));
    w.bytes(name.data(), name.size());
    w.u8(static_cast<uint8_t>(t));
    core::Shape shape;
    switch (t) {
      case core::EntryType::F32: shape = file.f32(name).shape(); break;
      case core::EntryType::I64: shape = file.i64(name).shape(); break;
      case core::EntryType::U64: shape = {static_cast<int64_t>(file.u64(name).size())}; break;
      case core::EntryType::Text: shape = {static_cast<int64_t>(file.text(name).size())}; break;
    }
    RC_ASSERT(shape.size() <= static_cast<size_t>(kMaxDims), "checkpoint entry with more than 8 dims: " + name);
    w.u8(static_cast<uint8_t>(shape.size()));
    w.u16(0);
    for (int64_t d : shape) w.u64(static_cast<uint64_t>(d));
    switch (t) {
      case core::EntryType::F32: { const auto& v = file.f32(name); w.f32_array(v.data(), static_cast<size_t>(v.numel())); break; }
      case core::EntryType::I64: for (int64_t v : file.i64(name).values()) w.u64(static_cast<uint64_t>(v)); break;
      case core::EntryType::U64: for (uint64_t v : file.u64(name)) w.u64(v); break;
      case core::EntryType::Text: { const auto& s = file.text(name); w.bytes(s.data(), s.size()); break; }
    }
  }
  auto& out = w.data();
  const uint64_t total = out.size() + kTrailerBytes;
  for (int i = 0; i < 8; ++i) out[16 + i] = static_cast<uint8_t>(total >> (8 * i));  // the header's size field
  append_le(out, crc32(out.data(), out.size()), 4);
  return std::move(out);
}

// ---- decode ---------------------------------------------------------------------------------

core::Bundle decode_checkpoint(const std::vector<uint8_t>& b, const std::string& source) {
  auto le32 = [&](size_t at) { return static_cast<uint32_t>(load_le(b.data() + at, 4)); };
  auto le64 = [&](size_t at) { return load_le(b.data() + at, 8); };

  // The first 16 bytes (magic, version, byte-order mark) keep their meaning in every version.
  if (b.empty()) rc::fail(source + ": empty file, not a reschunk checkpoint");
  if (b.size() < 8 || std::memcmp(b.data(), kCheckpointMagic, 8) != 0) {
    if (b.size() < 8 && std::memcmp(b.data(), kCheckpointMagic, b.size()) == 0)
      rc::fail(source + ": truncated checkpoint: only " + std::to_string(b.size()) + " bytes");
    rc::fail(source + ": not a reschunk checkpoint (the file does not start with the checkpoint magic bytes)");
  }
  if (b.size() < kHeaderBytes + kTrailerBytes)
    rc::fail(source + ": truncated checkpoint: " + std::to_string(b.size()) + " bytes, shorter than the " +
             std::to_string(kHeaderBytes + kTrailerBytes) + "-byte header and checksum");
  const uint32_t version = le32(8);
  if (version != kCheckpointVersion)
    rc::fail(source + ": unsupported checkpoint format version " + std::to_string(version) + " (this program reads version " +
             std::to_string(kCheckpointVersion) + ")");
  const uint32_t bom = le32(12);
  if (bom != kByteOrderMark) {
    std::ostringstream os;
    os << std::hex << "0x" << bom;
    rc::fail(source + ": bad byte-order mark " + os.str() + " (expected 0xa0b0c0d stored little-endian): written by a non-conforming writer or corrupted");
  }
  const uint64_t total = le64(16);
  if (total != b.size()) {
    if (total > b.size())
      rc::fail(source + ": truncated checkpoint: the header says " + std::to_string(total) + " bytes, the file has " + std::to_string(b.size()));
    rc::fail(source + ": checkpoint has " + std::to_string(b.size() - total) + " unexpected bytes after its end (header says " +
             std::to_string(total) + " bytes)");
  }
  const size_t body = b.size() - kTrailerBytes;
  const uint32_t stored_crc = le32(body);
  const uint32_t actual_crc = crc32(b.data(), body);
  if (stored_crc != actual_crc) {
    std::ostringstream os;
    os << std::hex << "stored 0x" << stored_crc << ", computed 0x" << actual_crc;
    rc::fail(source + ": corrupted checkpoint: CRC-32 mismatch (" + os.str() + ")");
  }
  const uint64_t count = le64(24);

  core::Bundle file;
  file.source = source;
  Reader r(b, body, source);
  r.skip(kHeaderBytes);
  for (uint64_t e = 0; e < count; ++e) {
    const std::string where = source + ": entry " + std::to_string(e);
    const uint32_t name_len = r.u32("name length");
    if (name_len == 0 || name_len > core::Bundle::kMaxNameBytes) rc::fail(where + ": bad name length " + std::to_string(name_len));
    r.need(name_len, "name");
    std::string name(reinterpret_cast<const char*>(r.here()), name_len);
    r.skip(name_len);
    if (!core::Bundle::valid_name(name)) rc::fail(where + ": bad entry name " + core::quote_untrusted(name) + " (allowed: A-Z a-z 0-9 _ . : / -)");
    if (file.has(name)) rc::fail(source + ": duplicate checkpoint entry " + core::quote_untrusted(name));
    const uint8_t type = r.u8("type");
    if (type < 1 || type > 4) rc::fail(where + " (" + core::quote_untrusted(name) + "): unknown entry type " + std::to_string(type));
    const uint8_t ndim = r.u8("ndim");
    if (ndim > kMaxDims) rc::fail(where + " (" + core::quote_untrusted(name) + "): " + std::to_string(ndim) + " dims (at most 8)");
    r.u16("reserved");
    core::Shape shape(ndim);
    for (auto& d : shape) {
      const uint64_t v = r.u64("dimension");
      if (v > (uint64_t{1} << 40)) rc::fail(where + " (" + core::quote_untrusted(name) + "): implausible dimension " + std::to_string(v));
      d = static_cast<int64_t>(v);
    }
    const uint64_t n = checked_numel(shape, where + " (" + core::quote_untrusted(name) + ")");
    const auto et = static_cast<core::EntryType>(type);
    if ((et == core::EntryType::U64 || et == core::EntryType::Text) && ndim != 1)
      rc::fail(where + " (" + core::quote_untrusted(name) + "): " + core::entry_type_name(et) + " entries must be 1-D");
    const uint64_t width = et == core::EntryType::F32 ? 4 : et == core::EntryType::Text ? 1 : 8;
    r.need(n * width, "payload");  // n <= 2^40 (checked_numel), width <= 8: no overflow
    switch (et) {
      case core::EntryType::F32: {
        core::Tensor t(shape);
        for (uint64_t i = 0; i < n; ++i) {
          const uint32_t bits = r.u32("f32");
          std::memcpy(&t.data()[i], &bits, 4);
        }
        file.set(name, std::move(t));
        break;
      }
      case core::EntryType::I64: {
        core::IntTensor t(shape);
        for (uint64_t i = 0; i < n; ++i) t.data()[i] = static_cast<int64_t>(r.u64("i64"));
        file.set(name, std::move(t));
        break;
      }
      case core::EntryType::U64: {
        std::vector<uint64_t> v(n);
        for (auto& x : v) x = r.u64("u64");
        file.set_u64(name, std::move(v));
        break;
      }
      case core::EntryType::Text: {
        std::string s(reinterpret_cast<const char*>(r.here()), n);
        r.skip(n);
        file.set_text(name, std::move(s));
        break;
      }
    }
  }
  if (r.pos() != body)
    rc::fail(source + ": malformed checkpoint: " + std::to_string(body - r.pos()) + " bytes left after the " + std::to_string(count) + " entries");
  return file;
}

// ---- files ----------------------------------------------------------------------------------

void write_checkpoint_file(const std::string& path, const core::Bundle& file) {
  const auto bytes = encode_checkpoint(file);
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

core::Bundle read_checkpoint_file(const std::string& path) {
  const std::string text = core::read_input_file(path, "a checkpoint file");
  const std::vector<uint8_t> bytes(text.begin(), text.end());
  return decode_checkpoint(bytes, core::shown_path(path));
}

}  // namespace rc::io
