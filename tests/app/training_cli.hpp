// Helpers for tests that run a training command of the reschunk program (train, demo) as a child
// process, watch its log.csv grow and signal it: start it, count its logged steps, and a
// synthetic configuration small enough for a test.
#pragma once

#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "app/motion_cli.hpp"

namespace rc::testing {

// Starts `bin_path() ARGS` with stdout into `out_log` and stderr into `err_log` (into `out_log`
// too when empty); returns the child's pid.
inline pid_t spawn_reschunk(const std::vector<std::string>& args, const std::string& out_log, const std::string& err_log = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    FILE* out = std::fopen(out_log.c_str(), "wb");
    FILE* err = err_log.empty() ? out : std::fopen(err_log.c_str(), "wb");
    if (out) dup2(fileno(out), 1);
    if (err) dup2(fileno(err), 2);
    std::vector<char*> argv;
    std::string bin = bin_path();
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

// The `train` rows of a run's log.csv so far (0 while the file does not exist).
inline int train_rows(const std::string& log_csv) {
  std::ifstream in(log_csv);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) n += line.rfind("train,", 0) == 0;
  return n;
}

// A synthetic run small enough for a test: DIR/tiny.cfg, five steps per epoch, every step
// logged; its path.
inline std::string write_tiny_config(const TempDir& dir) {
  return dir.write("tiny.cfg",
                   "dataset = synthetic\nhidden = 8\nencoder_hidden = 8\nencoder_mlp_hidden = 8\n"
                   "synthetic_train = 4\nsynthetic_val = 2\nsynthetic_frames = 80\nsteps_per_epoch = 5\n"
                   "batch = 8\nlog_every = 1\npatience = 0\n");
}

}  // namespace rc::testing
