// Where tests find the source tree, the shared oracle bundles and the unpacked data.
//
//   RESCHUNK_SOURCE  project root (set by `make test` and ctest; default "..", the build dir's parent)
//   RESCHUNK_SHARED  folder with oracle/ and data/ (default: <root>/../shared)
//   RESCHUNK_DATA    unpacked datasets, holding h36m/ and cmu/ (default: <root>/build/data)
//   RESCHUNK_BIN     the reschunk program (default: <root>/build/reschunk)
//   REQUIRE_DATA=1   a missing data folder or bundle is a failure instead of a skip (CI sets it)
//   RESCHUNK_TIME_SCALE  factor on the tests' wall-clock bounds (default 1); `make cross-test`
//                    sets it for qemu-user, which emulates the target 10-30x slower than native
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace rc::testing {

inline std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return (v && *v) ? std::string(v) : fallback;
}

inline std::string source_dir() { return env_or("RESCHUNK_SOURCE", ".."); }
inline std::string shared_dir() { return env_or("RESCHUNK_SHARED", source_dir() + "/../shared"); }
inline std::string data_dir() { return env_or("RESCHUNK_DATA", source_dir() + "/build/data"); }
inline std::string bin_path() { return env_or("RESCHUNK_BIN", source_dir() + "/build/reschunk"); }
inline std::string golden_dir() { return source_dir() + "/tests/golden"; }
inline bool data_required() { return env_or("REQUIRE_DATA", "0") == "1"; }
// Wall-clock bounds are about speed on the machine that runs the test, not about results; an
// emulator scales them (values below 1 or unparsable are taken as 1).
inline double time_scale() {
  const double s = std::atof(env_or("RESCHUNK_TIME_SCALE", "1").c_str());
  return s > 1.0 ? s : 1.0;
}

}  // namespace rc::testing

// Skips the test when `path` does not exist (fails under REQUIRE_DATA=1), saying how to get it.
#define RC_REQUIRE_PATH(path)                                                                     \
  do {                                                                                            \
    const std::string rc_path_ = (path);                                                          \
    if (!std::filesystem::exists(rc_path_)) {                                                     \
      if (::rc::testing::data_required()) FAIL() << "required test input missing: " << rc_path_; \
      GTEST_SKIP() << "test input missing: " << rc_path_                                          \
                   << " (unpack the data with ../shared/data/unpack.sh build/data, or set "       \
                      "RESCHUNK_DATA / RESCHUNK_SHARED; see README.md)";                          \
    }                                                                                             \
  } while (0)
