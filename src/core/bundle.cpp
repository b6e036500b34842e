// core::Bundle accessors and setters (contract: bundle.hpp).
#include "core/bundle.hpp"

#include <cmath>

#include "core/error.hpp"
#include "core/quote.hpp"

namespace rc::core {

const char* entry_type_name(EntryType t) {
  switch (t) {
    case EntryType::F32: return "f32";
    case EntryType::I64: return "i64";
    case EntryType::U64: return "u64";
    case EntryType::Text: return "text";
  }
  return "?";
}

bool Bundle::valid_name(const std::string& s) {
  if (s.empty() || s.size() > kMaxNameBytes) return false;
  for (const char ch : s) {
    const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
                    ch == '_' || ch == '.' || ch == ':' || ch == '/' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

std::string Bundle::where() const { return source.empty() ? std::string("bundle") : source; }

bool Bundle::has(const std::string& name) const { return entries_.count(name) != 0; }

bool Bundle::has_f32(const std::string& name) const {
  auto it = entries_.find(name);
  return it != entries_.end() && std::holds_alternative<Tensor>(it->second);
}

bool Bundle::has_i64(const std::string& name) const {
  auto it = entries_.find(name);
  return it != entries_.end() && std::holds_alternative<IntTensor>(it->second);
}

const Bundle::Entry& Bundle::entry(const std::string& name) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) fail(where() + ": no entry named " + quote_untrusted(name, 80));
  return it->second;
}

EntryType Bundle::type(const std::string& name) const {
  return static_cast<EntryType>(entry(name).index() + 1);
}

const Bundle::Entry& Bundle::get(const std::string& name, EntryType want) const {
  auto it = entries_.find(name);
  if (it == entries_.end()) {
    fail(where() + ": no entry named " + quote_untrusted(name, 80) + " (expected " + entry_type_name(want) + ")");
  }
  const auto found = static_cast<EntryType>(it->second.index() + 1);
  if (found != want) {
    fail(where() + ": entry " + quote_untrusted(name, 80) + " is " + entry_type_name(found) + ", expected " + entry_type_name(want));
  }
  return it->second;
}

const Tensor& Bundle::f32(const std::string& name) const { return std::get<Tensor>(get(name, EntryType::F32)); }
const IntTensor& Bundle::i64(const std::string& name) const { return std::get<IntTensor>(get(name, EntryType::I64)); }
const std::vector<uint64_t>& Bundle::u64(const std::string& name) const {
  return std::get<U64Array>(get(name, EntryType::U64)).values;
}
const std::string& Bundle::text(const std::string& name) const { return std::get<std::string>(get(name, EntryType::Text)); }

int64_t Bundle::i64_scalar(const std::string& name) const {
  const IntTensor& t = i64(name);
  if (t.numel() != 1) {
    fail(where() + ": entry " + quote_untrusted(name, 80) + " has shape " + shape_str(t.shape()) + ", expected a single value");
  }
  return t[0];
}

float Bundle::f32_scalar(const std::string& name) const {
  const Tensor& t = f32(name);
  if (t.numel() != 1) {
    fail(where() + ": entry " + quote_untrusted(name, 80) + " has shape " + shape_str(t.shape()) + ", expected a single value");
  }
  return t[0];
}

void Bundle::put(const std::string& name, Entry e) {
  if (!valid_name(name)) {
    fail("bundle: invalid entry name " + quote_untrusted(name) + " (allowed: 1-" + std::to_string(kMaxNameBytes) +
         " of A-Z a-z 0-9 _ . : / -)");
  }
  if (!entries_.count(name)) order_.push_back(name);
  entries_[name] = std::move(e);
}

void Bundle::set(const std::string& name, Tensor t) { put(name, std::move(t)); }
void Bundle::set(const std::string& name, IntTensor t) { put(name, std::move(t)); }
void Bundle::set_i64_scalar(const std::string& name, int64_t v) { put(name, IntTensor(Shape{}, v)); }
void Bundle::set_u64(const std::string& name, std::vector<uint64_t> v) {
  U64Array a;
  a.shape = {static_cast<int64_t>(v.size())};
  a.values = std::move(v);
  put(name, std::move(a));
}
void Bundle::set_text(const std::string& name, std::string text) { put(name, std::move(text)); }

void Bundle::erase(const std::string& name) {
  if (!entries_.erase(name)) return;
  for (size_t i = 0; i < order_.size(); ++i) {
    if (order_[i] == name) {
      order_.erase(order_.begin() + static_cast<std::ptrdiff_t>(i));
      break;
    }
  }
}

void require_state_entry(const Bundle& b, const std::string& name, const std::string& user) {
  if (!b.has(name)) fail(b.source + ": state entry " + quote_untrusted(name, 80) + " is missing (needed for " + user + ")");
}

const Tensor& state_f32(const Bundle& b, const std::string& name, const Shape& want, const std::string& user) {
  require_state_entry(b, name, user);
  const Tensor& t = b.f32(name);
  if (t.shape() != want)
    fail(b.source + ": state entry " + quote_untrusted(name, 80) + " has shape " + shape_str(t.shape()) + ", " + user + " needs " +
         shape_str(want));
  require_finite_state(b.source, name, t);
  return t;
}

void require_finite_state(const std::string& source, const std::string& name, const Tensor& t) {
  for (int64_t i = 0; i < t.numel(); ++i)
    if (!std::isfinite(t[i]))
      fail(source + ": state entry " + quote_untrusted(name, 80) + " holds " + (std::isnan(t[i]) ? "NaN" : t[i] > 0 ? "+inf" : "-inf") +
           " at element " + std::to_string(i) + " (of " + shape_str(t.shape()) + "); a model's weights and buffers must be finite");
}

}  // namespace rc::core
