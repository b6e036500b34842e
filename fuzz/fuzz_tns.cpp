// libFuzzer harness: tns bundles (core/tns.hpp). parse_tns on the bytes; a bundle that parses is
// written with format_tns and parsed again, and must give the same names, dtypes, shapes and
// value bits (NaN payloads aside) and the same comments.
#include <cmath>
#include <variant>

#include "io/tns.hpp"
#include "fuzz_common.hpp"

namespace {

bool same_f32(float a, float b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void check_same(const rc::core::Bundle& a, const rc::core::Bundle& b) {
  if (a.names() != b.names()) rc::fuzz::finding("tns round trip changed the tensor names");
  if (a.comments != b.comments) rc::fuzz::finding("tns round trip changed the comments");
  for (const auto& n : a.names()) {
    const auto& ea = a.entry(n);
    const auto& eb = b.entry(n);
    if (ea.index() != eb.index()) rc::fuzz::finding("tns round trip changed the dtype of " + n);
    if (const auto* t = std::get_if<rc::core::Tensor>(&ea)) {
      const auto& u = std::get<rc::core::Tensor>(eb);
      if (t->shape() != u.shape()) rc::fuzz::finding("tns round trip changed the shape of " + n);
      for (int64_t i = 0; i < t->numel(); ++i)
        if (!same_f32(t->data()[i], u.data()[i])) rc::fuzz::finding("tns round trip changed a value of " + n);
    } else {
      const auto& t2 = std::get<rc::core::IntTensor>(ea);
      const auto& u2 = std::get<rc::core::IntTensor>(eb);
      if (t2.shape() != u2.shape() || t2.values() != u2.values()) rc::fuzz::finding("tns round trip changed " + n);
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return rc::fuzz::run([&] {
    const rc::core::Bundle first = rc::io::parse_tns(text, "fuzz.tns");
    std::string written;
    try {
      written = rc::io::format_tns(first);
    } catch (const rc::Error&) {
      return;  // e.g. a comment with a lone CR inside: readable, not writable as it is
    }
    rc::core::Bundle second;
    try {
      second = rc::io::parse_tns(written, "rewritten.tns");
    } catch (const rc::Error& e) {
      rc::fuzz::finding(std::string("format_tns wrote text parse_tns refuses: ") + e.what());
    }
    check_same(first, second);
  });
}
