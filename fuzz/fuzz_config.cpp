// libFuzzer harness: `key = value` run configurations (train/config_file.hpp, run_config.hpp).
// parse_run_config on the bytes (every key, the one model-config validation with its bounds and
// memory estimate); a configuration that is accepted is formatted, parsed again and must format
// to the same text.
#include "fuzz_common.hpp"
#include "run/run_config.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  rc::fuzz::limit_models();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  return rc::fuzz::run([&] {
    const rc::run::RunConfig cfg = rc::run::parse_run_config(text, "fuzz.cfg");
    const std::string written = rc::run::format_run_config(cfg);
    rc::run::RunConfig again;
    try {
      again = rc::run::parse_run_config(written, "rewritten.cfg");
    } catch (const rc::Error& e) {
      rc::fuzz::finding(std::string("format_run_config wrote a configuration the parser refuses: ") + e.what());
    }
    if (rc::run::format_run_config(again) != written) rc::fuzz::finding("config round trip changed the configuration");
  });
}
