// Shared by the libFuzzer harnesses (docs/fuzzing.md). A harness feeds the bytes to one reader:
// an rc::Error is the correct rejection of bad input and ends the run normally; anything else
// escapes LLVMFuzzerTestOneInput and is a finding: another exception (std::terminate -> abort),
// a sanitizer report, a crash, a timeout or an allocation above libFuzzer's -malloc_limit_mb.
// A reader with a writer is checked for parse -> write -> parse giving the same content.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/error.hpp"
#include "model/resources.hpp"

namespace rc::fuzz {

// A property the harness checks failed: print and abort, which libFuzzer records as a crash.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::abort();
}

// Runs `body`; rc::Error is a clean rejection.
template <class F>
int run(F&& body) {
  try {
    body();
  } catch (const rc::Error&) {
  }
  return 0;
}

// Models the harnesses build stay small: the memory estimate refuses anything above 64 MiB.
inline void limit_models() { rc::model::set_memory_limit(uint64_t{64} << 20); }

}  // namespace rc::fuzz
