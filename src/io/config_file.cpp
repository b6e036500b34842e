// `key = value` configuration files: parser and typed reader with file:line errors.
#include "io/config_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "core/input_file.hpp"

namespace rc::io {

namespace {

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return s.substr(a, b - a);
}

bool valid_key(const std::string& k) {
  if (k.empty()) return false;
  for (char c : k)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '.')) return false;
  return true;
}

bool parse_int64(const std::string& s, int64_t& out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (errno != 0 || end != s.c_str() + s.size()) return false;
  out = v;
  return true;
}

}  // namespace

std::vector<KeyValue> parse_key_values(const std::string& text, const std::string& source) {
  std::vector<KeyValue> out;
  std::map<std::string, int> seen;
  std::istringstream in(text);
  std::string raw;
  int line = 0;
  while (std::getline(in, raw)) {
    ++line;
    std::string s = raw;
    const size_t hash = s.find('#');
    if (hash != std::string::npos) s = s.substr(0, hash);
    s = trim(s);
    if (s.empty()) continue;
    const size_t eq = s.find('=');
    const std::string at = source + ":" + std::to_string(line) + ": ";
    if (eq == std::string::npos) rc::fail(at + "expected 'key = value', found " + core::quote_untrusted(trim(raw)));
    KeyValue kv{trim(s.substr(0, eq)), trim(s.substr(eq + 1)), line};
    if (!valid_key(kv.key)) rc::fail(at + "bad key " + core::quote_untrusted(kv.key) + " (lower-case letters, digits, '_' and '.' only)");
    if (kv.value.empty()) rc::fail(at + "key " + core::quote_untrusted(kv.key) + " has no value");
    if (seen.count(kv.key))
      rc::fail(at + "key " + core::quote_untrusted(kv.key) + " given twice (first on line " + std::to_string(seen[kv.key]) + ")");
    seen[kv.key] = line;
    out.push_back(std::move(kv));
  }
  return out;
}

std::vector<KeyValue> read_key_value_file(const std::string& path) {
  return parse_key_values(core::read_input_file(path, "a config file (key = value lines)", kMaxConfigFileBytes), core::shown_path(path));
}

KeyValueReader::KeyValueReader(std::vector<KeyValue> entries, std::string source)
    : entries_(std::move(entries)), source_(std::move(source)), used_(entries_.size(), false) {
  for (size_t i = 0; i < entries_.size(); ++i) index_[entries_[i].key] = i;
}

bool KeyValueReader::has(const std::string& key) const { return index_.count(key) != 0; }

const KeyValue* KeyValueReader::find(const std::string& key) {
  auto it = index_.find(key);
  if (it == index_.end()) return nullptr;
  used_[it->second] = true;
  return &entries_[it->second];
}

std::string KeyValueReader::where(const std::string& key) const {
  auto it = index_.find(key);
  if (it == index_.end()) return source_ + ": ";
  return source_ + ":" + std::to_string(entries_[it->second].line) + ": ";
}

bool KeyValueReader::get_int(const std::string& key, int64_t& out, int64_t min, int64_t max) {
  const KeyValue* kv = find(key);
  if (!kv) return false;
  int64_t v = 0;
  if (!parse_int64(kv->value, v) || v < min || v > max)
    rc::fail(where(key) + "key '" + key + "': expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
             "], found " + core::quote_untrusted(kv->value));
  out = v;
  return true;
}

bool KeyValueReader::get_int(const std::string& key, int& out, int min, int max) {
  int64_t v = out;
  if (!get_int(key, v, min, max)) return false;
  out = static_cast<int>(v);
  return true;
}

bool KeyValueReader::get_double(const std::string& key, double& out, double min, double max) {
  const KeyValue* kv = find(key);
  if (!kv) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(kv->value.c_str(), &end);
  if (errno != 0 || end != kv->value.c_str() + kv->value.size() || !std::isfinite(v) || v < min || v > max) {
    std::ostringstream os;
    os << where(key) << "key '" << key << "': expected a number in [" << min << ", " << max << "], found " << core::quote_untrusted(kv->value);
    rc::fail(os.str());
  }
  out = v;
  return true;
}

bool KeyValueReader::get_float(const std::string& key, float& out, double min, double max) {
  double v = out;
  if (!get_double(key, v, min, max)) return false;
  out = static_cast<float>(v);
  return true;
}

bool KeyValueReader::get_bool(const std::string& key, bool& out) {
  const KeyValue* kv = find(key);
  if (!kv) return false;
  const std::string& v = kv->value;
  if (v == "true" || v == "1" || v == "yes") out = true;
  else if (v == "false" || v == "0" || v == "no") out = false;
  else rc::fail(where(key) + "key '" + key + "': expected true or false, found " + core::quote_untrusted(v));
  return true;
}

bool KeyValueReader::get_string(const std::string& key, std::string& out) {
  const KeyValue* kv = find(key);
  if (!kv) return false;
  out = kv->value;
  return true;
}

bool KeyValueReader::get_choice(const std::string& key, std::string& out, const std::vector<std::string>& allowed) {
  const KeyValue* kv = find(key);
  if (!kv) return false;
  for (const auto& a : allowed)
    if (kv->value == a) { out = a; return true; }
  std::string list;
  for (const auto& a : allowed) list += (list.empty() ? "" : " | ") + a;
  rc::fail(where(key) + "key '" + key + "': expected one of " + list + ", found " + core::quote_untrusted(kv->value));
}

bool KeyValueReader::get_int_list(const std::string& key, std::vector<int>& out, int min, int max) {
  const KeyValue* kv = find(key);
  if (!kv) return false;
  std::vector<int> v;
  std::string item;
  std::istringstream in(kv->value);
  while (std::getline(in, item, ',')) {
    item = trim(item);
    int64_t x = 0;
    if (!parse_int64(item, x) || x < min || x > max)
      rc::fail(where(key) + "key '" + key + "': expected a comma-separated list of integers in [" + std::to_string(min) + ", " +
               std::to_string(max) + "], found item " + core::quote_untrusted(item));
    v.push_back(static_cast<int>(x));
  }
  if (v.empty()) rc::fail(where(key) + "key '" + key + "': empty list");
  out = std::move(v);
  return true;
}

void KeyValueReader::finish() const {
  for (size_t i = 0; i < entries_.size(); ++i)
    if (!used_[i])
      rc::fail(source_ + ":" + std::to_string(entries_[i].line) + ": unknown key " + core::quote_untrusted(entries_[i].key));
}

}  // namespace rc::io
