// core::Bundle accessors (contract: bundle.hpp).
#include "core/bundle.hpp"

#include "core/error.hpp"

namespace rc::core {

bool Bundle::valid_name(const std::string& s) {
  if (s.empty()) return false;
  for (const char ch : s) {
    const bool ok = (ch >= 'A' && ch <= 'Z') || (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') ||
                    ch == '_' || ch == '.' || ch == ':' || ch == '/' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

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
  if (it == entries_.end()) {
    fail((source.empty() ? std::string("bundle") : source) + ": no tensor named '" + name + "'");
  }
  return it->second;
}

const Tensor& Bundle::f32(const std::string& name) const {
  const Entry& e = entry(name);
  if (!std::holds_alternative<Tensor>(e)) {
    fail((source.empty() ? std::string("bundle") : source) + ": tensor '" + name + "' is i64, expected f32");
  }
  return std::get<Tensor>(e);
}

const IntTensor& Bundle::i64(const std::string& name) const {
  const Entry& e = entry(name);
  if (!std::holds_alternative<IntTensor>(e)) {
    fail((source.empty() ? std::string("bundle") : source) + ": tensor '" + name + "' is f32, expected i64");
  }
  return std::get<IntTensor>(e);
}

int64_t Bundle::i64_scalar(const std::string& name) const {
  const IntTensor& t = i64(name);
  if (t.numel() != 1) {
    fail((source.empty() ? std::string("bundle") : source) + ": tensor '" + name + "' has shape " +
         shape_str(t.shape()) + ", expected a single value");
  }
  return t[0];
}

float Bundle::f32_scalar(const std::string& name) const {
  const Tensor& t = f32(name);
  if (t.numel() != 1) {
    fail((source.empty() ? std::string("bundle") : source) + ": tensor '" + name + "' has shape " +
         shape_str(t.shape()) + ", expected a single value");
  }
  return t[0];
}

void Bundle::set(const std::string& name, Tensor t) {
  if (!valid_name(name)) fail("bundle: invalid tensor name '" + name + "' (allowed: A-Z a-z 0-9 _ . : / -)");
  if (!entries_.count(name)) order_.push_back(name);
  entries_[name] = std::move(t);
}

void Bundle::set(const std::string& name, IntTensor t) {
  if (!valid_name(name)) fail("bundle: invalid tensor name '" + name + "' (allowed: A-Z a-z 0-9 _ . : / -)");
  if (!entries_.count(name)) order_.push_back(name);
  entries_[name] = std::move(t);
}

}  // namespace rc::core
