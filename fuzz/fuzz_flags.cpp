// libFuzzer harness: command-line flags (app/flags.hpp). The bytes are split at NUL into words
// and parsed by a Flags object declaring flags of every kind (valued with and without default,
// boolean, positional required and optional, and the global --memory-limit); every declared
// flag is then read through each getter. It does not run the commands behind the flags: the
// bad-input corpus test (tests/app/bad_input_test.cpp) drives those through the program.
#include <iostream>
#include <sstream>

#include "app/flags.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> words(1);
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == 0) words.emplace_back();
    else words.back() += static_cast<char>(data[i]);
  }
  if (words.size() > 64) words.resize(64);
  return rc::fuzz::run([&] {
    // --help prints the help text to std::cout: keep it off the fuzzer's output.
    std::ostringstream sink;
    std::streambuf* old = std::cout.rdbuf(sink.rdbuf());
    struct Restore {
      std::streambuf* b;
      ~Restore() { std::cout.rdbuf(b); }
    } restore{old};
    rc::app::Flags f("reschunk fuzz");
    f.add("out", "a path");
    f.add("batch", "an integer", "128");
    f.add("lr", "a number", "2e-4");
    f.add("steps", "an integer without default");
    f.add_bool("resume", "a switch");
    f.add_positional("FILE", "required positional");
    f.add_positional("MORE", "optional positional", false);
    if (!f.parse(words)) return;
    for (const char* n : {"out", "batch", "lr", "steps", "resume", "FILE", "MORE", "memory-limit"}) {
      if (!f.has(n)) continue;
      try { (void)f.str(n); } catch (const rc::Error&) {}
      try { (void)f.integer(n); } catch (const rc::Error&) {}
      try { (void)f.integer(n, -5, 5); } catch (const rc::Error&) {}
      try { (void)f.number(n); } catch (const rc::Error&) {}
      (void)f.flag(n);
    }
    (void)f.help();
  });
}
