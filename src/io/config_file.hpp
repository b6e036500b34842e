// The `key = value` text format of configuration files (docs/training.md "Config files").
//
// One setting per line: `key = value`; `#` starts a comment (whole line or after the value);
// blank lines are ignored; keys are lower-case letters, digits, '_' and '.'; a key may appear
// once. KeyValueReader hands out typed values and, in finish(), refuses every key nobody asked
// for. Every error names the file and line ("cfg/a.cfg:7: ..."). This file knows no key names:
// the model and training keys are in run/run_config.hpp.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rc::io {

struct KeyValue {
  std::string key, value;
  int line = 0;
};

// Parses text; `source` is the file name used in messages.
std::vector<KeyValue> parse_key_values(const std::string& text, const std::string& source);
// Config files are a few hundred bytes; a larger file (or an endless device such as /dev/zero)
// is refused at this limit instead of the 2 GiB every reader accepts.
inline constexpr uint64_t kMaxConfigFileBytes = uint64_t{1} << 20;
std::vector<KeyValue> read_key_value_file(const std::string& path);

class KeyValueReader {
 public:
  KeyValueReader(std::vector<KeyValue> entries, std::string source);

  bool has(const std::string& key) const;
  // Each getter leaves `out` unchanged when the key is absent and returns whether it was present.
  bool get_int(const std::string& key, int64_t& out, int64_t min, int64_t max);
  bool get_int(const std::string& key, int& out, int min, int max);
  bool get_double(const std::string& key, double& out, double min, double max);
  bool get_float(const std::string& key, float& out, double min, double max);
  bool get_bool(const std::string& key, bool& out);            // true/false, 1/0, yes/no
  bool get_string(const std::string& key, std::string& out);    // any non-empty value
  bool get_choice(const std::string& key, std::string& out, const std::vector<std::string>& allowed);
  bool get_int_list(const std::string& key, std::vector<int>& out, int min, int max);  // "0, 1, 1"
  // rc::Error naming file and line of the first key no getter asked for.
  void finish() const;
  // "file:line: " prefix for errors about a key's value found by the caller.
  std::string where(const std::string& key) const;

 private:
  const KeyValue* find(const std::string& key);
  std::vector<KeyValue> entries_;
  std::string source_;
  std::map<std::string, size_t> index_;
  std::vector<bool> used_;
};

}  // namespace rc::io
