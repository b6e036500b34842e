// libFuzzer harness: CSV motion tables (motion/csv_motion.hpp). parse_csv_motion on the bytes
// (first byte: strict or inspect mode); a strict table that parses is formatted and parsed
// again and must have the same columns and value bits; it also goes through clip_from_csv.
#include "fuzz_common.hpp"
#include "motion/clip.hpp"
#include "motion/csv_motion.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const bool lenient = (data[0] & 1) != 0;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  return rc::fuzz::run([&] {
    const rc::motion::CsvTable t = rc::motion::parse_csv_motion(text, "fuzz.csv", lenient);
    if (lenient) return;
    const std::string written = rc::motion::format_csv_motion(t);
    rc::motion::CsvTable u;
    try {
      u = rc::motion::parse_csv_motion(written, "rewritten.csv");
    } catch (const rc::Error& e) {
      rc::fuzz::finding(std::string("format_csv_motion wrote text the parser refuses: ") + e.what());
    }
    if (u.columns != t.columns || u.rows != t.rows) rc::fuzz::finding("csv round trip changed the table's shape");
    if (u.data.size() != t.data.size()) rc::fuzz::finding("csv round trip changed the number of values");
    for (size_t i = 0; i < t.data.size(); ++i)  // bit equality, -0.0 included
      if (std::memcmp(&u.data[i], &t.data[i], sizeof(double)) != 0) rc::fuzz::finding("csv round trip changed value " + std::to_string(i));
    (void)rc::motion::clip_from_csv(t);
  });
}
