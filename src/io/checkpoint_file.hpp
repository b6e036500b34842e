// The checkpoint container: an ordered list of named, typed arrays (f32 / i64 / u64 tensors and
// UTF-8 text) in a versioned little-endian binary file with a CRC-32 trailer
// (docs/checkpoint_format.md). This file only knows bytes and names; what the names mean (model
// state, Adam moments, RNG and sampler state) is run/checkpoint.hpp.
//
// Reading refuses, with a message naming the file and the problem, anything that is not exactly
// a complete, uncorrupted file of a version this build reads. Writing goes to a temporary file
// that is renamed into place, so an interrupted write never leaves a truncated checkpoint.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "core/tensor.hpp"

namespace rc::io {

inline constexpr char kCheckpointMagic[8] = {'R', 'C', 'H', 'K', 'P', 'T', '\r', '\n'};
inline constexpr uint32_t kCheckpointVersion = 1;
inline constexpr uint32_t kByteOrderMark = 0x0A0B0C0Du;

enum class EntryType : uint8_t { F32 = 1, I64 = 2, U64 = 3, Text = 4 };
const char* entry_type_name(EntryType t);

struct U64Array {
  core::Shape shape;
  std::vector<uint64_t> values;
};

class CheckpointFile {
 public:
  using Entry = std::variant<core::Tensor, core::IntTensor, U64Array, std::string>;

  // Setters replace an existing entry of the same name (keeping its position).
  void set_f32(const std::string& name, core::Tensor t);
  void set_i64(const std::string& name, core::IntTensor t);
  void set_i64_scalar(const std::string& name, int64_t v);
  void set_u64(const std::string& name, std::vector<uint64_t> v);   // 1-D
  void set_text(const std::string& name, std::string text);

  bool has(const std::string& name) const;
  EntryType type(const std::string& name) const;
  // Accessors throw rc::Error naming `source` and the entry when absent or of another type.
  const core::Tensor& f32(const std::string& name) const;
  const core::IntTensor& i64(const std::string& name) const;
  int64_t i64_scalar(const std::string& name) const;
  const std::vector<uint64_t>& u64(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  const std::vector<std::string>& names() const { return order_; }
  void erase(const std::string& name);   // no-op if absent (used by tests to build bad files)

  std::string source = "<memory>";       // file name, for error messages

 private:
  void put(const std::string& name, Entry e);
  const Entry& get(const std::string& name, EntryType want) const;
  std::vector<std::string> order_;
  std::map<std::string, Entry> entries_;
};

// CRC-32 (IEEE 802.3 polynomial, reflected, as zlib's crc32): crc32(data, n) of "123456789" is
// 0xCBF43926. `crc` continues a previous value.
uint32_t crc32(const uint8_t* data, size_t n, uint32_t crc = 0);

std::vector<uint8_t> encode_checkpoint(const CheckpointFile& file);
// `source` names the bytes in error messages.
CheckpointFile decode_checkpoint(const std::vector<uint8_t>& bytes, const std::string& source);

void write_checkpoint_file(const std::string& path, const CheckpointFile& file);  // temp + rename
CheckpointFile read_checkpoint_file(const std::string& path);

// Writes `bytes` to path via path + ".tmp" and a rename (shared by the train outputs).
void write_file_atomic(const std::string& path, const std::string& bytes);

}  // namespace rc::io
