// Signals that end a training run (train, demo) without losing it: SIGINT, SIGTERM, SIGHUP (the
// terminal closed) and SIGPIPE (stdout's reader went away, as in `reschunk train | head -1`).
// While an InterruptGuard lives, the handler only records the signal; the training loop reads
// caught_signal() between steps, saves last.ckpt at the step reached, and the command reports
// on stderr and exits 128 + the signal's number (130, 143, 129, 141). A write to a closed pipe
// then fails with EPIPE instead of killing the process, so the save still happens.
#pragma once

namespace rc::app {

class InterruptGuard {
 public:
  InterruptGuard();   // installs the handlers, clears the recorded signal
  ~InterruptGuard();  // restores the previous handlers
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  void (*old_[4])(int);
};

int caught_signal();                 // 0 while none arrived
const char* signal_name(int sig);    // "SIGINT", "SIGTERM", "SIGHUP", "SIGPIPE" or "a signal"

}  // namespace rc::app
