// tns v1 bundles: an ordered list of named f32 / i64 tensors in a text file (format spec:
// docs/tns.md, identical to the oracle's FORMAT.md). This is how golden values, oracle
// bundles and model exports enter and leave the project.
//
// Reading errors name the file, the line and what was expected. Writing goes to a temporary
// file that is renamed into place, so a failed write never leaves a complete-looking file.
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

  std::vector<std::string> comments;   // '#' lines (without the '#'), written after line 1
  std::string source;                  // file name it was read from (for error messages)

 private:
  std::vector<std::string> order_;
  std::map<std::string, Entry> entries_;
};

Bundle read_tns(const std::string& path);
Bundle parse_tns(const std::string& text, const std::string& source_name);
void write_tns(const std::string& path, const Bundle& bundle);
std::string format_tns(const Bundle& bundle);

}  // namespace rc::core
