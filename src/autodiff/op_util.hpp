// Small helpers shared by the ops_*.cpp files (not part of the public API).
//
// Shape-error messages, recording a backward closure, and the chunked parallel loop that every
// elementwise kernel uses. The loops write disjoint outputs only, so results do not depend on
// the thread count (core/thread_pool.hpp). No differentiation rules live here.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include "autodiff/var.hpp"
#include "core/error.hpp"
#include "core/thread_pool.hpp"

namespace rc::ad::detail {

using NodePtr = std::shared_ptr<Node>;

// Elementwise loops below this many elements run inline (thread hand-off costs more).
constexpr int64_t kParallelGrain = 1 << 15;

[[noreturn]] inline void shape_fail(const char* op, const Shape& a, const Shape& b,
                                    const std::string& expected) {
  fail(std::string(op) + ": shape mismatch: " + core::shape_str(a) + " vs " + core::shape_str(b) +
       " (" + expected + ")");
}

[[noreturn]] inline void arg_fail(const char* op, const std::string& what) {
  fail(std::string(op) + ": " + what);
}

// Runs body(begin, end) over [0, n): in parallel chunks when n is large, inline otherwise.
template <class Body>
void parallel_range(int64_t n, int64_t grain, Body&& body) {
  if (n <= 0) return;
  if (n < 2 * grain || core::num_threads() <= 1) {
    body(int64_t{0}, n);
    return;
  }
  core::parallel_for(n, grain, [&body](int64_t b, int64_t e) { body(b, e); });
}

// Records fn on the current tape; fn(out_node) runs during backward only if `out` received a
// gradient (out_node.grad holds it, out_node.value the forward result).
template <class Fn>
void record(const Var& out, Fn&& fn) {
  NodePtr on = out.node();
  tape().record([on = std::move(on), fn = std::forward<Fn>(fn)]() mutable {
    if (!on->has_grad()) return;
    fn(static_cast<const Node&>(*on));
  });
}

}  // namespace rc::ad::detail
