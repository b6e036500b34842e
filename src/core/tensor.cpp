// Tensor bookkeeping: construction, shape checks, reshape. No arithmetic lives here.
#include "core/tensor.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"
#include "core/thread_pool.hpp"

namespace rc::core {

int64_t shape_numel(const Shape& shape) {
  int64_t n = 1;
  for (int64_t d : shape) {
    if (d < 0) fail("negative dimension in shape " + shape_str(shape));
    n *= d;
  }
  return n;
}

std::string shape_str(const Shape& shape) {
  std::ostringstream out;
  out << "[";
  for (size_t i = 0; i < shape.size(); ++i) out << (i ? ", " : "") << shape[i];
  out << "]";
  return out.str();
}

int normalize_axis(int axis, int ndim, const char* op) {
  const int resolved = axis < 0 ? axis + ndim : axis;
  if (resolved < 0 || resolved >= ndim) {
    fail(std::string(op) + ": axis " + std::to_string(axis) + " out of range for a " +
         std::to_string(ndim) + "-d tensor");
  }
  return resolved;
}

void fill_values(float* p, int64_t n, float v) {
  constexpr int64_t kGrain = int64_t(1) << 16;
  if (n < 4 * kGrain) {
    std::fill(p, p + n, v);
    return;
  }
  auto body = [p, v](int64_t b, int64_t e) { std::fill(p + b, p + e, v); };
  parallel_for(n, kGrain, [&body](int64_t b, int64_t e) { body(b, e); });  // one reference: no heap call
}

Tensor::Tensor(Shape shape, float fill) : shape_(std::move(shape)), data_(static_cast<size_t>(shape_numel(shape_))) {
  fill_values(data_.data(), numel(), fill);
}

Tensor Tensor::uninit(Shape shape) {
  Tensor t;
  t.shape_ = std::move(shape);
  t.data_.resize(static_cast<size_t>(shape_numel(t.shape_)));  // ValueAllocator: no value written
  return t;
}

Tensor::Tensor(Shape shape, const std::vector<float>& values)
    : shape_(std::move(shape)), data_(values.begin(), values.end()) {
  if (shape_numel(shape_) != static_cast<int64_t>(data_.size())) {
    fail("Tensor: shape " + shape_str(shape_) + " needs " + std::to_string(shape_numel(shape_)) +
         " values, got " + std::to_string(data_.size()));
  }
}

int64_t Tensor::dim(int axis) const { return shape_[static_cast<size_t>(normalize_axis(axis, ndim(), "Tensor::dim"))]; }

float Tensor::item() const {
  if (data_.size() != 1) fail("Tensor::item: tensor of shape " + shape_str(shape_) + " is not a single value");
  return data_[0];
}

static Shape resolve_reshape(const Shape& from, Shape to) {
  int infer = -1;
  int64_t known = 1;
  for (size_t i = 0; i < to.size(); ++i) {
    if (to[i] == -1) {
      if (infer >= 0) fail("reshape: more than one -1 in " + shape_str(to));
      infer = static_cast<int>(i);
    } else {
      known *= to[i];
    }
  }
  const int64_t n = shape_numel(from);
  if (infer >= 0) {
    if (known == 0 || n % known != 0) fail("reshape: cannot reshape " + shape_str(from) + " to " + shape_str(to));
    to[static_cast<size_t>(infer)] = n / known;
  }
  if (shape_numel(to) != n) fail("reshape: cannot reshape " + shape_str(from) + " to " + shape_str(to));
  return to;
}

Tensor Tensor::reshaped(const Shape& new_shape) const {
  Tensor out = *this;
  out.reshape_inplace(new_shape);
  return out;
}

void Tensor::reshape_inplace(const Shape& new_shape) { shape_ = resolve_reshape(shape_, new_shape); }

void Tensor::fill(float value) { fill_values(data_.data(), numel(), value); }

IntTensor::IntTensor(Shape shape, int64_t fill)
    : shape_(std::move(shape)), data_(static_cast<size_t>(shape_numel(shape_)), fill) {}

IntTensor::IntTensor(Shape shape, const std::vector<int64_t>& values)
    : shape_(std::move(shape)), data_(values.begin(), values.end()) {
  if (shape_numel(shape_) != static_cast<int64_t>(data_.size())) {
    fail("IntTensor: shape " + shape_str(shape_) + " needs " + std::to_string(shape_numel(shape_)) +
         " values, got " + std::to_string(data_.size()));
  }
}

void check_same_shape(const Shape& a, const Shape& b, const char* op) {
  if (a != b) fail(std::string(op) + ": shape mismatch: " + shape_str(a) + " vs " + shape_str(b));
}

Tensor transpose_last_two(const Tensor& t) {
  if (t.ndim() != 3) fail("transpose_last_two: expected a rank-3 tensor, got " + shape_str(t.shape()));
  const int64_t B = t.dim(0), M = t.dim(1), N = t.dim(2);
  Tensor out({B, N, M});
  for (int64_t b = 0; b < B; ++b)
    for (int64_t m = 0; m < M; ++m)
      for (int64_t n = 0; n < N; ++n) out[(b * N + n) * M + m] = t[(b * M + m) * N + n];
  return out;
}

}  // namespace rc::core
