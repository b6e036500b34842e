// SIGINT during `reschunk demo`, through the real program: once training has logged steps, the
// demo saves last.ckpt at the step reached, says so in one line on stderr, skips the evaluation
// and exits 130 (app/interrupt_guard.hpp, as `reschunk train` does); the checkpoint's step and
// the last row of log.csv are the same step.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "app/training_cli.hpp"
#include "io/checkpoint_file.hpp"
#include "train/loss_log.hpp"

namespace rc::testing {
namespace {

TEST(DemoInterrupt, SigintDuringTrainingSavesTheStepReachedAndSaysSoInOneLine) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const std::string cfg = write_tiny_config(dir);
  const std::string run = dir.file("demo"), out = dir.file("stdout.txt"), err = dir.file("stderr.txt");
  // More steps than the test waits for: only the signal ends this run.
  const pid_t pid = spawn_reschunk({"demo", "--config", cfg, "--out", run, "--steps", "100000", "--threads", "1"}, out, err);
  ASSERT_GT(pid, 0);
  const int kLogged = 3;  // training has started: this many steps are in log.csv
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(120.0 * time_scale());
  while (train_rows(run + "/log.csv") < kLogged && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  const bool started = train_rows(run + "/log.csv") >= kLogged;
  kill(pid, SIGINT);
  int raw = 0;
  waitpid(pid, &raw, 0);
  const std::string output = read_all(out), errors = read_all(err);
  ASSERT_TRUE(started) << "no " << kLogged << " logged steps within the deadline\n" << output << errors;
  ASSERT_TRUE(WIFEXITED(raw)) << "killed instead of a clean exit\n" << output << errors;
  EXPECT_EQ(WEXITSTATUS(raw), 130) << output << errors;

  const int64_t step = io::read_checkpoint_file(run + "/last.ckpt").i64_scalar("progress/step");
  EXPECT_GE(step, kLogged);
  EXPECT_LT(step, 100000);
  const std::vector<train::LogRow> rows = train::read_log(run + "/log.csv");
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.back().step, step) << "log.csv ends at another step than last.ckpt";
  EXPECT_EQ(errors, "reschunk demo: interrupted by SIGINT at step " + std::to_string(step) + "; saved " + run +
                        "/last.ckpt (log.csv ends at the same step); no evaluation\n");
  // No evaluation: no prediction figure, no result line; no temporary file left behind.
  EXPECT_FALSE(std::filesystem::exists(run + "/prediction.svg"));
  EXPECT_EQ(output.find("demo model_mpjpe_mm="), std::string::npos) << output;
  for (const auto& p : std::filesystem::directory_iterator(run))
    EXPECT_EQ(p.path().filename().string().find(".tmp"), std::string::npos) << "left behind: " << p.path();
}

}  // namespace
}  // namespace rc::testing
