// SIGINT / SIGTERM / SIGHUP / SIGPIPE during `reschunk train`, through the real program: the run is signalled at a
// random point (after a random number of logged steps), must exit 130 / 143 with last.ckpt at
// the step reached and a message saying how to resume; `--resume` then reaches the same final
// state as an uninterrupted run of the same length: every checkpoint entry bit-identical
// (except the wall-clock progress/elapsed_s) and the same log rows (elapsed_s aside).
// `reschunk inspect` prints the step of the interrupted checkpoint.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "app/training_cli.hpp"
#include "io/checkpoint_file.hpp"
#include "train/loss_log.hpp"

namespace rc::testing {
namespace {

void expect_same_checkpoints(const std::string& a_path, const std::string& b_path) {
  const core::Bundle a = io::read_checkpoint_file(a_path), b = io::read_checkpoint_file(b_path);
  ASSERT_EQ(a.names(), b.names());
  for (const auto& n : a.names()) {
    if (n == "progress/elapsed_s") continue;  // wall-clock time
    const core::EntryType t = a.type(n);
    ASSERT_EQ(t, b.type(n)) << n;
    if (t == core::EntryType::F32) {
      const auto& x = a.f32(n);
      const auto& y = b.f32(n);
      ASSERT_EQ(x.shape(), y.shape()) << n;
      EXPECT_EQ(std::memcmp(x.data(), y.data(), sizeof(float) * static_cast<size_t>(x.numel())), 0) << n << " differs";
    } else if (t == core::EntryType::I64) {
      EXPECT_EQ(a.i64(n).values(), b.i64(n).values()) << n;
    } else if (t == core::EntryType::U64) {
      EXPECT_EQ(a.u64(n), b.u64(n)) << n;
    } else {
      EXPECT_EQ(a.text(n), b.text(n)) << n;
    }
  }
}

void expect_same_logs(const std::string& a_path, const std::string& b_path) {
  const auto a = train::read_log(a_path), b = train::read_log(b_path);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].kind, b[i].kind) << i;
    EXPECT_EQ(a[i].epoch, b[i].epoch) << i;
    EXPECT_EQ(a[i].step, b[i].step) << i;
    EXPECT_EQ(a[i].samples, b[i].samples) << i;
    // Bit equality of the logged losses (the log text is their shortest exact form).
    EXPECT_EQ(std::memcmp(&a[i].kl, &b[i].kl, 8), 0) << "row " << i << " kl";
    EXPECT_EQ(std::memcmp(&a[i].nll_1, &b[i].nll_1, 8), 0) << "row " << i << " nll_1";
    EXPECT_EQ(std::memcmp(&a[i].nll_2, &b[i].nll_2, 8), 0) << "row " << i << " nll_2";
    EXPECT_EQ(std::memcmp(&a[i].loss, &b[i].loss, 8), 0) << "row " << i << " loss";
  }
}

void interrupt_and_resume(int sig) {
  TempDir dir;
  const std::string cfg = write_tiny_config(dir);
  const int kSteps = 30;
  const std::vector<std::string> common = {"train", "--config", cfg, "--max-steps", std::to_string(kSteps), "--threads", "1"};
  auto with_out = [&](const std::string& out) {
    std::vector<std::string> a = common;
    a.push_back("--out");
    a.push_back(out);
    return a;
  };

  const std::string straight = dir.file("straight");
  CliResult r = run_reschunk(dir, with_out(straight));
  ASSERT_EQ(r.status, 0) << r.output;

  // The interrupted run: signal after a random number (1 .. kSteps - 5) of logged train rows.
  std::random_device rd;
  std::mt19937 gen(rd());
  const int after = std::uniform_int_distribution<int>(1, kSteps - 5)(gen);
  const std::string cut = dir.file("cut"), log = dir.file("cut_output.txt");
  const pid_t pid = spawn_reschunk(with_out(cut), log);
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(120.0 * time_scale());
  while (train_rows(cut + "/log.csv") < after && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, sig);
  int raw = 0;
  waitpid(pid, &raw, 0);
  const std::string output = read_all(log);
  ASSERT_TRUE(WIFEXITED(raw)) << "killed instead of a clean exit\n" << output;
  const int status = WEXITSTATUS(raw);
  const core::Bundle last = io::read_checkpoint_file(cut + "/last.ckpt");
  const int64_t step = last.i64_scalar("progress/step");
  if (status == 0) {
    // The signal came during the last step: the run finished normally.
    EXPECT_EQ(step, kSteps) << output;
  } else {
    EXPECT_EQ(status, 128 + sig) << output;
    EXPECT_GE(step, after) << output;
    EXPECT_LT(step, kSteps) << output;
    const std::string name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
    EXPECT_NE(output.find("interrupted by " + name), std::string::npos) << output;
    EXPECT_NE(output.find("--resume"), std::string::npos) << output;
    EXPECT_NE(output.find("at step " + std::to_string(step)), std::string::npos) << output;
    CliResult ins = run_reschunk(dir, {"inspect", cut + "/last.ckpt"});
    EXPECT_EQ(ins.status, 0) << ins.output;
    EXPECT_NE(ins.output.find("\nstep " + std::to_string(step) + "\n"), std::string::npos) << ins.output;
    r = run_reschunk(dir, {"train", "--out", cut, "--resume", "--max-steps", std::to_string(kSteps), "--threads", "2"});
    ASSERT_EQ(r.status, 0) << r.output;
  }
  for (const auto& p : std::filesystem::directory_iterator(cut))
    EXPECT_EQ(p.path().filename().string().find(".tmp"), std::string::npos) << "left behind: " << p.path();
  expect_same_checkpoints(straight + "/last.ckpt", cut + "/last.ckpt");
  expect_same_logs(straight + "/log.csv", cut + "/log.csv");
}

TEST(TrainInterrupt, SigintAtARandomStepThenResumeMatchesAStraightRun) {
  RC_REQUIRE_BINARY();
  interrupt_and_resume(SIGINT);
}

TEST(TrainInterrupt, SigtermAtARandomStepThenResumeMatchesAStraightRun) {
  RC_REQUIRE_BINARY();
  interrupt_and_resume(SIGTERM);
}

TEST(TrainInterrupt, SighupAtARandomStepThenResumeMatchesAStraightRun) {
  RC_REQUIRE_BINARY();
  interrupt_and_resume(SIGHUP);
}

// `reschunk train | head -1`: the reader leaves after one line, the next write raises SIGPIPE;
// the run saves the step reached, says so on stderr and exits 141 instead of dying silently.
TEST(TrainInterrupt, SigpipeSavesTheStepReached) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const std::string cfg = write_tiny_config(dir);
  const std::string run = dir.file("run"), status = dir.file("status"), err = dir.file("err");
  const std::string cmd = "{ '" + bin_path() + "' train --config '" + cfg + "' --max-steps 100000 --threads 1 --out '" + run + "' 2> '" + err +
                          "'; echo $? > '" + status + "'; } | head -1 > /dev/null";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(read_all(status), "141\n") << read_all(err);
  EXPECT_NE(read_all(err).find("interrupted by SIGPIPE"), std::string::npos) << read_all(err);
  const core::Bundle last = io::read_checkpoint_file(run + "/last.ckpt");
  EXPECT_LT(last.i64_scalar("progress/step"), 100000);
}

// A refused --resume (malformed log.csv) changes nothing in the run folder; a good one removes the
// temporary files a killed writer left (their own naming only).
TEST(TrainInterrupt, RefusedResumeWritesNothingAndGoodResumeRemovesStaleTemporaries) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const std::string cfg = write_tiny_config(dir);
  const std::string run = dir.file("run");
  CliResult r = run_reschunk(dir, {"train", "--config", cfg, "--max-steps", "2", "--threads", "1", "--out", run});
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string config = read_all(run + "/config.cfg"), log = read_all(run + "/log.csv");
  const std::string marked = "# edited\n" + config;
  std::ofstream(run + "/config.cfg", std::ios::binary) << marked;
  const std::string bad_log = log.substr(0, log.find('\n') + 1) + "train,not,a,row\n" + log.substr(log.find('\n') + 1);
  std::ofstream(run + "/log.csv", std::ios::binary) << bad_log;
  std::ofstream(run + "/last.ckpt.tmp-0123456789abcdef") << "partial";
  std::ofstream(run + "/log.csv.tmp-fedcba9876543210") << "partial";
  std::ofstream(run + "/loss.svg.tmp-00000000ffffffff") << "partial";
  r = run_reschunk(dir, {"train", "--out", run, "--resume", "--max-steps", "4", "--threads", "1"});
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("log.csv:2"), std::string::npos) << r.output;
  EXPECT_EQ(read_all(run + "/config.cfg"), marked);
  EXPECT_EQ(read_all(run + "/log.csv"), bad_log);
  EXPECT_TRUE(std::filesystem::exists(run + "/last.ckpt.tmp-0123456789abcdef"));
  EXPECT_TRUE(std::filesystem::exists(run + "/log.csv.tmp-fedcba9876543210"));

  std::ofstream(run + "/log.csv", std::ios::binary) << log;
  std::ofstream(run + "/last.ckpt.tmp-other") << "not ours";
  r = run_reschunk(dir, {"train", "--out", run, "--resume", "--max-steps", "4", "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_FALSE(std::filesystem::exists(run + "/last.ckpt.tmp-0123456789abcdef"));
  EXPECT_FALSE(std::filesystem::exists(run + "/log.csv.tmp-fedcba9876543210"));
  EXPECT_FALSE(std::filesystem::exists(run + "/loss.svg.tmp-00000000ffffffff"));
  EXPECT_TRUE(std::filesystem::exists(run + "/last.ckpt.tmp-other"));
  EXPECT_EQ(io::read_checkpoint_file(run + "/last.ckpt").i64_scalar("progress/step"), 4);
}

TEST(TrainInterrupt, InspectPrintsTheStepOfCheckpointsAndBundles) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const std::string cfg = dir.write("tiny.cfg",
                                    "dataset = synthetic\nhidden = 8\nencoder_hidden = 8\nencoder_mlp_hidden = 8\n"
                                    "synthetic_train = 4\nsynthetic_val = 2\nsynthetic_frames = 80\nsteps_per_epoch = 2\n");
  const std::string run = dir.file("run");
  CliResult r = run_reschunk(dir, {"train", "--config", cfg, "--out", run, "--batch", "8", "--max-steps", "3", "--threads", "1"});
  ASSERT_EQ(r.status, 0) << r.output;
  r = run_reschunk(dir, {"inspect", run + "/last.ckpt"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("\nstep 3\n"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("kind: training"), std::string::npos) << r.output;
  r = run_reschunk(dir, {"export", "--checkpoint", run + "/last.ckpt", "--out", dir.file("w.tns")});
  ASSERT_EQ(r.status, 0) << r.output;
  r = run_reschunk(dir, {"inspect", dir.file("w.tns")});
  ASSERT_EQ(r.status, 0) << r.output;
  // Exported weights carry the BatchNorm counter: one train-mode batch per optimiser step.
  EXPECT_NE(r.output.find("\nstep 3 (from start_gcn.bn1d.num_batches_tracked)\n"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace rc::testing
