// The program, not the library, chooses the thread count: `--threads N` wins, else
// RESCHUNK_THREADS, else the hardware count (src/app/flags.cpp). A bad RESCHUNK_THREADS is a
// one-line error with exit status 2, and the numbers do not depend on the count.
#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>
#include <string>

#include "app/motion_cli.hpp"

namespace rc::app {
namespace {

using rc::testing::TempDir;

// Sets or clears an environment variable for one scope (the child process inherits it).
class EnvGuard {
 public:
  EnvGuard(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) saved_ = old;
    if (value) setenv(name, value, 1);
    else unsetenv(name);
  }
  ~EnvGuard() {
    if (saved_) setenv(name_, saved_->c_str(), 1);
    else unsetenv(name_);
  }
  EnvGuard(const EnvGuard&) = delete;
  EnvGuard& operator=(const EnvGuard&) = delete;

 private:
  const char* name_;
  std::optional<std::string> saved_;
};

TEST(ThreadsCli, EnvironmentIsReadByTheProgramAndValidated) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const std::string bundle = rc::testing::golden_dir() + "/j4_t9_n1.tns";
  for (const char* bad : {"0", "abc", "3x"}) {
    const EnvGuard env("RESCHUNK_THREADS", bad);
    const auto r = rc::testing::run_reschunk(dir, {"crosscheck", bundle});
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("RESCHUNK_THREADS: expected an integer in [1, 1024], got '"), std::string::npos) << r.output;
  }
  std::string first;
  for (const char* good : {"1", "3"}) {
    const EnvGuard env("RESCHUNK_THREADS", good);
    const auto r = rc::testing::run_reschunk(dir, {"crosscheck", bundle, "--out", dir.file("r.tns")});
    EXPECT_EQ(r.status, 0) << r.output;
    const std::string results = rc::testing::read_all(dir.file("r.tns"));
    if (first.empty()) first = results;
    EXPECT_EQ(results, first) << "RESCHUNK_THREADS=" << good;
  }
  // --threads is explicit and wins over the environment.
  const EnvGuard env("RESCHUNK_THREADS", "abc");
  const auto r = rc::testing::run_reschunk(dir, {"crosscheck", bundle, "--threads", "2"});
  EXPECT_EQ(r.status, 0) << r.output;
}

}  // namespace
}  // namespace rc::app
