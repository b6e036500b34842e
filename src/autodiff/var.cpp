// Var, Node and the per-thread Tape: the bookkeeping of reverse-mode differentiation.
//
// The tape is a flat array of backward closures in creation order, which is a topological order
// of the graph; backward() runs it in reverse with a plain loop (no recursion, no visited set).
// Each closure is destroyed right after it ran, so memory held by intermediates is released
// during the backward sweep. This file computes no derivatives itself (see src/kernels).
#include "autodiff/var.hpp"

#include <string>
#include <utility>

#include "core/error.hpp"
#include "core/thread_pool.hpp"

namespace rc::ad {

namespace {
thread_local Tape g_tape;
thread_local bool g_grad_enabled = true;

// dst += src, on the thread pool for large tensors (each element added once: no result depends
// on the split). Serial, it would be ~1% of a 2-thread training step at batch 128
// (`reschunk bench train --batch 128 --threads 2`).
void add_into(Tensor& dst, const Tensor& src) {
  float* d = dst.data();
  const float* s = src.data();
  const int64_t n = dst.numel();
  auto body = [d, s](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) d[i] += s[i];
  };
  constexpr int64_t kGrain = int64_t(1) << 16;
  if (n < 4 * kGrain) {
    body(0, n);
    return;
  }
  core::parallel_for(n, kGrain, [&body](int64_t b, int64_t e) { body(b, e); });  // one reference: no heap call
}
}  // namespace

// ---- Node ------------------------------------------------------------------------------------

// A leaf's gradient outlives the step (a parameter keeps it until zero_grad refills it), so its
// first one is allocated outside the recycled lists and never takes a block the next step's
// temporaries need (core/recycler.hpp LongLivedAllocations).
void Node::accumulate_grad(const Tensor& g) {
  core::check_same_shape(g.shape(), value.shape(), op);
  if (!has_grad()) {
    if (leaf) {
      core::LongLivedAllocations long_lived;
      grad = g;
    } else {
      grad = g;
    }
    return;
  }
  add_into(grad, g);
}

void Node::accumulate_grad(Tensor&& g) {
  core::check_same_shape(g.shape(), value.shape(), op);
  if (!has_grad()) {
    if (leaf) {
      core::LongLivedAllocations long_lived;
      grad = g;  // a copy in a long-lived block; g's block goes back to the lists
    } else {
      grad = std::move(g);
    }
    return;
  }
  add_into(grad, g);
}

Tensor& Node::grad_buffer() {
  if (!has_grad()) {
    if (leaf) {
      core::LongLivedAllocations long_lived;
      grad = Tensor(value.shape(), 0.0f);
    } else {
      grad = Tensor(value.shape(), 0.0f);
    }
  }
  return grad;
}

// ---- Var -------------------------------------------------------------------------------------

Var::Var(Tensor value, bool requires_grad) : node_(core::make_recycled_shared<Node>()) {
  node_->value = std::move(value);
  node_->requires_grad = requires_grad;
  node_->leaf = true;
}

Var Var::from_node(std::shared_ptr<Node> node) {
  RC_ASSERT(node != nullptr, "Var::from_node: null node");
  Var v;
  v.node_ = std::move(node);
  return v;
}

static Node& checked(const std::shared_ptr<Node>& n, const char* what) {
  if (!n) fail(std::string("Var::") + what + ": the Var is undefined (default-constructed)");
  return *n;
}

const Tensor& Var::value() const { return checked(node_, "value").value; }
Tensor& Var::mutable_value() { return checked(node_, "mutable_value").value; }
bool Var::requires_grad() const { return node_ && node_->requires_grad; }
void Var::set_requires_grad(bool on) { checked(node_, "set_requires_grad").requires_grad = on; }
bool Var::has_grad() const { return node_ && node_->has_grad(); }

const Tensor& Var::grad() const {
  const Node& n = checked(node_, "grad");
  if (!n.has_grad())
    fail(std::string("Var::grad: no gradient has reached this value (op '") + n.op + "', shape " +
         core::shape_str(n.value.shape()) + ")");
  return n.grad;
}

Tensor& Var::grad_buffer() { return checked(node_, "grad_buffer").grad_buffer(); }
void Var::zero_grad() {
  if (node_) node_->grad = Tensor();
}

// ---- Tape ------------------------------------------------------------------------------------

void Tape::backward(const Var& root) {
  if (!root.defined()) {
    clear();
    fail("backward: the root Var is undefined");
  }
  if (root.numel() != 1) {
    clear();
    fail("backward: the root must hold one value (got shape " + core::shape_str(root.shape()) +
         "); pass a seed gradient for other shapes");
  }
  backward(root, Tensor(root.shape(), 1.0f));
}

void Tape::backward(const Var& root, const Tensor& seed) {
  if (!root.defined()) {
    clear();
    fail("backward: the root Var is undefined");
  }
  if (!root.requires_grad()) {
    clear();
    fail("backward: the root does not require a gradient (no input requires one, or it was "
         "computed under NoGradGuard)");
  }
  if (seed.shape() != root.shape()) {
    clear();
    fail("backward: seed shape " + core::shape_str(seed.shape()) + " vs root shape " +
         core::shape_str(root.shape()));
  }
  // The entries run in place (the array keeps its capacity for the next step); record() refuses
  // while they run, and a closure that throws leaves an empty tape behind, not a half-run one.
  running_ = true;
  try {
    root.node()->accumulate_grad(seed);
    for (size_t i = entries_.size(); i-- > 0;) {
      entries_[i]();
      entries_[i].reset();  // release captured intermediates as soon as possible
    }
  } catch (...) {
    running_ = false;
    entries_.clear();
    throw;
  }
  running_ = false;
  entries_.clear();
}

void Tape::record(BackwardFn fn) {
  if (running_) fail("autodiff: an op was recorded while backward() ran (closures must not record)");
  entries_.push_back(std::move(fn));
}

Tape& tape() { return g_tape; }
bool grad_enabled() { return g_grad_enabled; }

NoGradGuard::NoGradGuard() : previous_(g_grad_enabled) { g_grad_enabled = false; }
NoGradGuard::~NoGradGuard() { g_grad_enabled = previous_; }

bool needs_grad(std::initializer_list<const Var*> inputs) {
  if (!g_grad_enabled) return false;
  for (const Var* v : inputs)
    if (v != nullptr && v->requires_grad()) return true;
  return false;
}

Var make_result(Tensor value, bool requires_grad, const char* op) {
  auto node = core::make_recycled_shared<Node>();
  node->value = std::move(value);
  node->requires_grad = requires_grad;
  node->op = op;
  return Var::from_node(std::move(node));
}

void backward(const Var& root) { tape().backward(root); }

}  // namespace rc::ad
