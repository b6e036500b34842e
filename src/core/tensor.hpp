// Tensor: an N-dimensional float32 array, row-major (the last index varies fastest), contiguous.
//
// Ownership is plain value semantics: a Tensor owns its vector of floats; copying a Tensor
// copies the data, moving it does not. Values and shapes live in recycled blocks
// (core/recycler.hpp), so a training step that repeats the previous one's sizes reuses them. There are no views and no strides: every operation that
// changes the layout (transpose, slice, ...) produces a new contiguous Tensor. This keeps every
// kernel a simple loop over contiguous memory, which is what the GEMM and a port want.
// IntTensor is the same for int64 values (labels, indices, tns "i64").
// See docs/tensor.md.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "core/recycler.hpp"

namespace rc::core {

using Shape = RecycledVector<int64_t>;

// The allocator of tensor values: recycled blocks, and a size-only construction leaves the
// elements uninitialised. Every Tensor constructor writes all values itself (a large fill runs
// on the thread pool: it is most of what a step's main thread does alone otherwise).
template <class T>
struct ValueAllocator : RecyclingAllocator<T> {
  template <class U>
  struct rebind {
    using other = ValueAllocator<U>;
  };
  ValueAllocator() noexcept = default;
  template <class U>
  ValueAllocator(const ValueAllocator<U>&) noexcept {}
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialised: no zeroing pass
  }
  template <class U, class... A>
  void construct(U* p, A&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(args)...);
  }
};
using FloatVector = std::vector<float, ValueAllocator<float>>;
inline bool operator==(const FloatVector& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

// p[0, n) = v; on the thread pool for large n (each range filled whole: no result depends on it).
void fill_values(float* p, int64_t n, float v);

int64_t shape_numel(const Shape& shape);         // product of dims (1 for a scalar, shape {})
std::string shape_str(const Shape& shape);       // "[2, 3, 4]"
// Resolves a possibly negative axis (-1 = last) against ndim; throws naming `op` if out of range.
int normalize_axis(int axis, int ndim, const char* op);

class Tensor {
 public:
  Tensor() = default;                            // scalar-less empty tensor: shape {0}
  explicit Tensor(Shape shape, float fill = 0.0f);
  Tensor(Shape shape, const std::vector<float>& values);  // copies; throws if sizes differ

  static Tensor scalar(float value) { return Tensor(Shape{}, value); }
  // A tensor whose values are NOT written (a recycled block holds an earlier step's numbers):
  // only for the output of a kernel that overwrites every element before anything reads it
  // (it saves Tensor(shape)'s zero fill, one write pass over the tensor; docs/memory.md).
  static Tensor uninit(Shape shape);
  static Tensor zeros_like(const Tensor& t) { return Tensor(t.shape(), 0.0f); }

  const Shape& shape() const { return shape_; }
  int ndim() const { return static_cast<int>(shape_.size()); }
  int64_t dim(int axis) const;                   // negative axes count from the end
  int64_t numel() const { return static_cast<int64_t>(data_.size()); }

  float* data() { return data_.data(); }
  const float* data() const { return data_.data(); }
  FloatVector& values() { return data_; }
  const FloatVector& values() const { return data_; }
  float& operator[](int64_t flat_index) { return data_[static_cast<size_t>(flat_index)]; }
  float operator[](int64_t flat_index) const { return data_[static_cast<size_t>(flat_index)]; }
  float item() const;                            // the single value of a 1-element tensor

  // Same data, new shape with the same element count (one dim may be -1). Copies.
  Tensor reshaped(const Shape& new_shape) const;
  // In-place shape change (no copy); throws if the element count differs.
  void reshape_inplace(const Shape& new_shape);

  void fill(float value);

 private:
  Shape shape_{0};
  FloatVector data_;
};

class IntTensor {
 public:
  IntTensor() = default;
  explicit IntTensor(Shape shape, int64_t fill = 0);
  IntTensor(Shape shape, const std::vector<int64_t>& values);  // copies

  const Shape& shape() const { return shape_; }
  int ndim() const { return static_cast<int>(shape_.size()); }
  int64_t numel() const { return static_cast<int64_t>(data_.size()); }
  int64_t* data() { return data_.data(); }
  const int64_t* data() const { return data_.data(); }
  RecycledVector<int64_t>& values() { return data_; }
  const RecycledVector<int64_t>& values() const { return data_; }
  int64_t& operator[](int64_t i) { return data_[static_cast<size_t>(i)]; }
  int64_t operator[](int64_t i) const { return data_[static_cast<size_t>(i)]; }

 private:
  Shape shape_{0};
  RecycledVector<int64_t> data_;
};

// Throws rc::Error "<op>: shape mismatch: [..] vs [..]" unless a and b are equal.
void check_same_shape(const Shape& a, const Shape& b, const char* op);
// [B, M, N] -> [B, N, M] (e.g. the model's [B, K, T] and the reference's eval layout [B, T, K]).
Tensor transpose_last_two(const Tensor& t);

}  // namespace rc::core
