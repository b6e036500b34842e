// Var: a tensor value on the autodiff tape, and the tape itself.
//
// Reverse mode: every differentiable op (src/nn, src/model) computes its output with a kernel
// and, when gradients are enabled and an input requires a gradient, records a backward closure
// on the current thread's Tape with record() below. The derivative rules live in src/kernels.
// Creation order is a topological order, so Tape::backward() simply runs the closures in reverse
// (iteratively, no recursion: a chain of 10^5 nodes is fine). Each closure reads its output's
// gradient and accumulates into its inputs' gradients.
//
// Leaves made with requires_grad = true are parameters: their gradients accumulate over
// backward() calls until zero_grad(). Intermediate values live as long as the tape (or a Var)
// holds them; backward() clears the tape.
// NoGradGuard turns recording off (inference): ops then only compute values.
// Nodes and closures live in recycled blocks (core/recycler.hpp), as tensors do: inside a
// RecyclingScope a step that repeats the previous one's ops makes no heap call.
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/recycler.hpp"
#include "core/tensor.hpp"

namespace rc::ad {

using core::Shape;
using core::Tensor;

struct Node {
  Tensor value;
  Tensor grad;                 // shape {0} until the first accumulation
  bool requires_grad = false;
  bool leaf = false;           // made by the Var constructor (a parameter when requires_grad)
  const char* op = "leaf";     // name of the op that produced it (for error messages)

  bool has_grad() const { return grad.numel() != 0 || (value.numel() == 0 && grad.shape() == value.shape()); }
  // grad += g (allocating zeros first if needed); g must have value's shape.
  void accumulate_grad(const Tensor& g);
  // grad += g, moving g in when there is no gradient yet (avoids a copy).
  void accumulate_grad(Tensor&& g);
  // Returns grad, allocated as zeros if absent (for kernels that accumulate in place).
  Tensor& grad_buffer();
};

class Var {
 public:
  Var() = default;
  explicit Var(Tensor value, bool requires_grad = false);
  static Var from_node(std::shared_ptr<Node> node);

  bool defined() const { return node_ != nullptr; }
  const Tensor& value() const;
  Tensor& mutable_value();           // for optimisers and loaders; not recorded
  const Shape& shape() const { return value().shape(); }
  int64_t dim(int axis) const { return value().dim(axis); }
  int ndim() const { return value().ndim(); }
  int64_t numel() const { return value().numel(); }
  bool requires_grad() const;
  void set_requires_grad(bool on);
  bool has_grad() const;
  const Tensor& grad() const;        // throws rc::Error if no gradient has reached this Var
  Tensor& grad_buffer();             // allocates zeros if absent
  void zero_grad();                  // drops the gradient (has_grad() becomes false)
  const std::shared_ptr<Node>& node() const { return node_; }

 private:
  std::shared_ptr<Node> node_;
};

// A move-only void() closure whose captures live in one recycled block (std::function would
// take its block from the plain heap for any capture larger than two pointers).
class BackwardFn {
 public:
  BackwardFn() = default;
  template <class F, class D = std::decay_t<F>, class = std::enable_if_t<!std::is_same_v<D, BackwardFn>>>
  explicit BackwardFn(F&& f) {
    static_assert(alignof(D) <= __STDCPP_DEFAULT_NEW_ALIGNMENT__, "BackwardFn: over-aligned capture");
    void* block = core::recycled_allocate(sizeof(D));
    try {
      obj_ = new (block) D(std::forward<F>(f));
    } catch (...) {
      core::recycled_deallocate(block, sizeof(D));
      throw;
    }
    call_ = [](void* o) { (*static_cast<D*>(o))(); };
    destroy_ = [](void* o) noexcept {
      static_cast<D*>(o)->~D();
      core::recycled_deallocate(o, sizeof(D));
    };
  }
  BackwardFn(BackwardFn&& o) noexcept : obj_(o.obj_), call_(o.call_), destroy_(o.destroy_) { o.obj_ = nullptr; }
  BackwardFn& operator=(BackwardFn&& o) noexcept {
    if (this != &o) {
      reset();
      obj_ = o.obj_, call_ = o.call_, destroy_ = o.destroy_;
      o.obj_ = nullptr;
    }
    return *this;
  }
  BackwardFn(const BackwardFn&) = delete;
  BackwardFn& operator=(const BackwardFn&) = delete;
  ~BackwardFn() { reset(); }

  void operator()() { call_(obj_); }
  explicit operator bool() const { return obj_ != nullptr; }
  // Destroys the closure (and what it captured) now.
  void reset() noexcept {
    if (obj_) destroy_(obj_);
    obj_ = nullptr;
  }

 private:
  void* obj_ = nullptr;
  void (*call_)(void*) = nullptr;
  void (*destroy_)(void*) noexcept = nullptr;
};

class Tape {
 public:
  // Throws rc::Error while backward() runs (a closure must not record).
  void record(BackwardFn fn);
  // Seeds d(root)/d(root) = 1 (root must hold one value, or `seed` gives its gradient), runs
  // every recorded closure in reverse order, then clears the tape (also when it throws).
  void backward(const Var& root);
  void backward(const Var& root, const Tensor& seed);
  void clear() { entries_.clear(); }  // keeps the capacity for the next step
  size_t size() const { return entries_.size(); }

 private:
  std::vector<BackwardFn> entries_;
  bool running_ = false;  // inside backward()
};

Tape& tape();               // the current thread's tape
bool grad_enabled();        // false inside a NoGradGuard

class NoGradGuard {
 public:
  NoGradGuard();
  ~NoGradGuard();
  NoGradGuard(const NoGradGuard&) = delete;
  NoGradGuard& operator=(const NoGradGuard&) = delete;

 private:
  bool previous_;
};

// ---- The one way an op joins the tape (every op in src/nn and src/model uses these) ----------
// An op computes its value with a kernel (src/kernels), wraps it with make_result, and, when
// needs_grad said so, calls record(out, fn) with a closure that calls the kernel's backward.

using NodePtr = std::shared_ptr<Node>;
// A list of Vars made during a step (recycled blocks, like the tensors).
using VarList = core::RecycledVector<Var>;

// Should this op record (grad on and some input needs grad)? Undefined Vars are ignored.
bool needs_grad(std::initializer_list<const Var*> inputs);
// A new non-leaf Var holding `value`, marked as requiring grad iff `requires_grad`.
Var make_result(Tensor value, bool requires_grad, const char* op);

// Records fn on the current tape; during backward, fn(out_node) runs only if `out` received a
// gradient (out_node.grad holds it, out_node.value the forward result).
template <class Fn>
void record(const Var& out, Fn&& fn) {
  NodePtr on = out.node();
  tape().record(BackwardFn([on = std::move(on), fn = std::forward<Fn>(fn)]() mutable {
    if (!on->has_grad()) return;
    fn(static_cast<const Node&>(*on));
  }));
}

// Inside a backward closure: the gradient buffer of an input that needs one (zeros on first
// use), for kernels that accumulate in place; nullptr when the input needs none.
inline Tensor* grad_target(const NodePtr& n) {
  if (!n || !n->requires_grad) return nullptr;
  return &n->grad_buffer();
}
// Inside a backward closure: adds a freshly computed gradient g to the input's (moving it in
// when there is none yet). No-op when the input needs none.
inline void give_grad(const NodePtr& n, Tensor&& g) {
  if (!n || !n->requires_grad) return;
  n->accumulate_grad(std::move(g));
}
inline bool wants_grad(const NodePtr& n) { return n && n->requires_grad; }

void backward(const Var& root);   // tape().backward(root)

}  // namespace rc::ad
