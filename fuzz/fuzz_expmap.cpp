// libFuzzer harness: exponential-map text (motion/expmap_text.hpp). parse_expmap_text on the
// bytes with the value count taken from line 1; a sequence that parses is formatted, parsed
// again and must have the same shape and value bits, and goes through clip_from_expmap (99 or
// 117 values) and downsample.
#include "fuzz_common.hpp"
#include "motion/clip.hpp"
#include "motion/expmap_text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return rc::fuzz::run([&] {
    const rc::motion::ExpmapSequence s = rc::motion::parse_expmap_text(text, "fuzz.txt", 0);
    const std::string written = rc::motion::format_expmap_text(s, "fuzz.txt");
    rc::motion::ExpmapSequence u;
    try {
      u = rc::motion::parse_expmap_text(written, "rewritten.txt", s.values_per_frame);
    } catch (const rc::Error& e) {
      rc::fuzz::finding(std::string("format_expmap_text wrote text the parser refuses: ") + e.what());
    }
    if (u.frames != s.frames || u.values_per_frame != s.values_per_frame) rc::fuzz::finding("expmap round trip changed the shape");
    for (size_t i = 0; i < s.data.size(); ++i)
      if (std::memcmp(&u.data[i], &s.data[i], sizeof(double)) != 0) rc::fuzz::finding("expmap round trip changed value " + std::to_string(i));
    (void)rc::motion::downsample(s, 2);
    (void)rc::motion::clip_from_expmap(s);
  });
}
