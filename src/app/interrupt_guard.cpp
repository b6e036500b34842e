// InterruptGuard (see interrupt_guard.hpp).
#include "app/interrupt_guard.hpp"

#include <atomic>
#include <csignal>

namespace rc::app {
namespace {

// Set by the handler, read between training steps. A lock-free atomic is one of the few things
// a signal handler may touch (C++17 [support.signal]); it may run on any thread.
std::atomic<int> g_caught_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the signal flag must be lock-free");

extern "C" void record_signal(int sig) { g_caught_signal.store(sig); }

constexpr int kSignals[4] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};

}  // namespace

InterruptGuard::InterruptGuard() {
  g_caught_signal.store(0);
  for (int i = 0; i < 4; ++i) old_[i] = std::signal(kSignals[i], record_signal);
}

InterruptGuard::~InterruptGuard() {
  for (int i = 0; i < 4; ++i) std::signal(kSignals[i], old_[i] == SIG_ERR ? SIG_DFL : old_[i]);
}

int caught_signal() { return g_caught_signal.load(); }

const char* signal_name(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : sig == SIGHUP ? "SIGHUP" : sig == SIGPIPE ? "SIGPIPE" : "a signal";
}

}  // namespace rc::app
