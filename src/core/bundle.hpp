// core::Bundle: the project's one named-tensor container. An ordered set of named entries
// (insertion order kept, names unique), each an f32 tensor, an i64 tensor, a 1-D u64 array or a
// UTF-8 text, plus free-text comment lines and the name of the file it came from (for error
// messages). Model state dicts, oracle bundles, model exports and checkpoints are Bundles; the
// I/O layer stores one as a tns text file (io/tns.hpp: f32 and i64 entries and comments) or as a
// binary checkpoint (io/checkpoint_file.hpp: every entry type, no comments). No I/O here.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

#include "core/tensor.hpp"

namespace rc::core {

// The numbers are the checkpoint format's entry type codes (docs/checkpoint_format.md) and the
// order of Bundle::Entry's alternatives.
enum class EntryType : uint8_t { F32 = 1, I64 = 2, U64 = 3, Text = 4 };
const char* entry_type_name(EntryType t);   // "f32", "i64", "u64", "text"

struct U64Array {
  Shape shape;
  std::vector<uint64_t> values;
};

class Bundle {
 public:
  using Entry = std::variant<Tensor, IntTensor, U64Array, std::string>;

  bool has(const std::string& name) const;
  bool has_f32(const std::string& name) const;
  bool has_i64(const std::string& name) const;
  EntryType type(const std::string& name) const;   // rc::Error if absent
  // Accessors throw rc::Error naming the bundle's source and the entry if it is absent, of
  // another type, or (the _scalar ones) not a single value.
  const Tensor& f32(const std::string& name) const;
  const IntTensor& i64(const std::string& name) const;
  int64_t i64_scalar(const std::string& name) const;
  float f32_scalar(const std::string& name) const;
  const std::vector<uint64_t>& u64(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  const Entry& entry(const std::string& name) const;
  const std::vector<std::string>& names() const { return order_; }  // insertion order

  // Setters replace an existing entry of the same name, keeping its position. Names must be
  // valid_name() (what a tns file can hold); rc::Error otherwise.
  void set(const std::string& name, Tensor t);
  void set(const std::string& name, IntTensor t);
  void set_i64_scalar(const std::string& name, int64_t v);
  void set_u64(const std::string& name, std::vector<uint64_t> v);   // 1-D
  void set_text(const std::string& name, std::string text);
  void erase(const std::string& name);   // no-op if absent

  // [A-Za-z0-9_.:/-]+, at most kMaxNameBytes bytes.
  static constexpr size_t kMaxNameBytes = 4096;
  static bool valid_name(const std::string& name);

  std::vector<std::string> comments;   // free-text lines (a tns file's '#' lines, without the '#')
  std::string source;                  // file name it was read from (for error messages)

 private:
  void put(const std::string& name, Entry e);
  const Entry& get(const std::string& name, EntryType want) const;
  std::string where() const;           // source, or "bundle"
  std::vector<std::string> order_;
  std::map<std::string, Entry> entries_;
};

// A model's state entries (parameters, buffers, step counts) read from a file are checked by
// these, so a bad state dict is refused in one wording wherever it is used. `user` names what
// needs the entry ("the model", "the blob"). rc::Error "<source>: state entry 'name' is missing
// (needed for <user>)"; state_f32 also requires a float32 tensor of shape `want` ("... has shape
// [a], <user> needs [b]") holding only finite values (require_finite_state).
void require_state_entry(const Bundle& b, const std::string& name, const std::string& user);
const Tensor& state_f32(const Bundle& b, const std::string& name, const Shape& want, const std::string& user);
// A crafted or damaged file can hold NaN or infinite weights behind a valid checksum; a model
// built from them predicts NaN for every input. rc::Error naming the first bad element:
// "<source>: state entry 'name' holds NaN at element 3 (of [504]); a model's weights and buffers
// must be finite".
void require_finite_state(const std::string& source, const std::string& name, const Tensor& t);

}  // namespace rc::core
