// Helpers for tests that run the reschunk program on motion files: locate the binary (skip the
// test if it has not been built) and run one command line, capturing stdout+stderr.
#pragma once

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "motion/temp_dir.hpp"
#include "support/paths.hpp"

namespace rc::testing {

#define RC_REQUIRE_BINARY()                                                                          \
  do {                                                                                              \
    if (!std::filesystem::exists(::rc::testing::bin_path()))                                        \
      GTEST_SKIP() << "reschunk binary not found at " << ::rc::testing::bin_path()                  \
                   << " (build it, or set RESCHUNK_BIN)";                                           \
  } while (0)

struct CliResult {
  int status = -1;
  std::string output;
};

// Runs `bin_path() ARGS` with the output captured in a file of `dir`. Arguments are quoted.
inline CliResult run_reschunk(const TempDir& dir, const std::vector<std::string>& args) {
  // Appends only: GCC 12 -O3 warns falsely (-Wrestrict) on "literal" + std::string.
  auto quote = [](std::string& out, const std::string& word) {
    out += '\'';
    out += word;
    out += '\'';
  };
  std::string cmd;
  quote(cmd, bin_path());
  for (const std::string& a : args) {
    cmd += ' ';
    quote(cmd, a);
  }
  const std::string log = dir.file("cli_output.txt");
  cmd += " > ";
  quote(cmd, log);
  cmd += " 2>&1";
  const int raw = std::system(cmd.c_str());
  CliResult r;
  r.status = (raw >= 0 && WIFEXITED(raw)) ? WEXITSTATUS(raw) : -1;
  r.output = read_all(log);
  std::filesystem::remove(log);
  return r;
}

// `reschunk ARGS` refused the way bad input must be: exit status 2 and `fragment` in its message.
inline ::testing::AssertionResult refused_with(const TempDir& dir, const std::vector<std::string>& args,
                                               const std::string& fragment) {
  const CliResult r = run_reschunk(dir, args);
  if (r.status == 2 && r.output.find(fragment) != std::string::npos) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "status " << r.status << " (expected 2), message expected to hold '" << fragment
                                       << "': " << r.output;
}

}  // namespace rc::testing
