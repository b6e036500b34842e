// core::Bundle: an ordered set of named f32 / i64 tensors (insertion order kept, names unique),
// with free-text comment lines and the name of the file it came from for error messages.
// It is the one named-tensor container of the project: model state dicts, oracle bundles and
// model exports are Bundles; io/tns.hpp reads and writes one as a tns text file. This header
// does no I/O.
#pragma once

#include <map>
#include <string>
#include <variant>
#include <vector>

#include "core/tensor.hpp"

namespace rc::core {

class Bundle {
 public:
  using Entry = std::variant<Tensor, IntTensor>;

  bool has(const std::string& name) const;
  bool has_f32(const std::string& name) const;
  bool has_i64(const std::string& name) const;
  // Throw rc::Error naming the bundle's source and the tensor if absent or of the other dtype.
  const Tensor& f32(const std::string& name) const;
  const IntTensor& i64(const std::string& name) const;
  int64_t i64_scalar(const std::string& name) const;
  float f32_scalar(const std::string& name) const;

  void set(const std::string& name, Tensor t);      // replaces, keeps first insertion position
  void set(const std::string& name, IntTensor t);
  const std::vector<std::string>& names() const { return order_; }  // insertion order
  const Entry& entry(const std::string& name) const;

  // Names are [A-Za-z0-9_.:/-]+ (what a tns file can hold).
  static bool valid_name(const std::string& name);

  std::vector<std::string> comments;   // '#' lines (without the '#'), written after line 1
  std::string source;                  // file name it was read from (for error messages)

 private:
  std::vector<std::string> order_;
  std::map<std::string, Entry> entries_;
};

}  // namespace rc::core
