// `reschunk train` end to end on built-in synthetic motion: a config file + flags, the run
// folder's outputs, --resume continuing to a larger step budget, and clear refusals.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/motion_cli.hpp"
#include "io/checkpoint_file.hpp"
#include "train/loss_log.hpp"

namespace rc::testing {
namespace {

TEST(TrainCommand, TrainsResumesAndRefuses) {
  RC_REQUIRE_BINARY();
  TempDir dir;
  const std::string cfg = dir.write("small.cfg",
                                    "# tiny run\ndataset = synthetic\nhidden = 8\nencoder_hidden = 8\nencoder_mlp_hidden = 8\n"
                                    "synthetic_train = 4\nsynthetic_val = 2\nsynthetic_frames = 80\nsteps_per_epoch = 2\n");
  const std::string run = dir.file("run");
  CliResult r = run_reschunk(dir, {"train", "--config", cfg, "--out", run, "--batch", "8", "--max-steps", "3", "--threads", "1",
                                   "--log-every", "1"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("samples/s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("validation nll_1/sample"), std::string::npos) << r.output;
  for (const char* f : {"log.csv", "loss.svg", "last.ckpt", "best.ckpt", "config.cfg"})
    EXPECT_TRUE(std::filesystem::exists(run + "/" + f)) << f;
  EXPECT_EQ(io::read_checkpoint_file(run + "/last.ckpt").i64_scalar("progress/step"), 3);

  EXPECT_TRUE(refused_with(dir, {"train", "--config", cfg, "--out", run, "--batch", "8", "--max-steps", "3"}, "pass --resume"));

  r = run_reschunk(dir, {"train", "--out", run, "--resume", "--max-steps", "5", "--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("resumed at step 3"), std::string::npos) << r.output;
  EXPECT_EQ(io::read_checkpoint_file(run + "/last.ckpt").i64_scalar("progress/step"), 5);
  int train_rows = 0;
  for (const auto& row : train::read_log(run + "/log.csv")) train_rows += row.kind == "train";
  EXPECT_EQ(train_rows, 5);

  EXPECT_TRUE(refused_with(dir, {"train", "--out", run, "--resume", "--seed", "9"}, "another configuration"));

  // The learning rate may change on resume: one stage of a step schedule.
  r = run_reschunk(dir, {"train", "--out", run, "--resume", "--max-steps", "6", "--lr", "1e-4"});
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("resumed at step 5, lr 0.0001 (the checkpoint's run used lr "), std::string::npos) << r.output;
  EXPECT_EQ(io::read_checkpoint_file(run + "/last.ckpt").i64_scalar("progress/step"), 6);

  const std::string bad = dir.write("bad.cfg", "dataset = synthetic\nhidden = wide\n");
  EXPECT_TRUE(refused_with(dir, {"train", "--config", bad, "--out", dir.file("run2")},
                           "bad.cfg:2: key 'hidden': expected an integer"));
}

}  // namespace
}  // namespace rc::testing
