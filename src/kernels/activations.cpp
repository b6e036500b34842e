// Elementwise layer math (see activations.hpp). Every index is computed on its own, so the
// split over threads never changes a result.
#include "kernels/activations.hpp"

#include "kernels/fast_math.hpp"

namespace rc::kernels {
namespace {
constexpr int64_t kGrain = 1 << 14;

template <class F>
void each(const Exec& ex, int64_t n, F&& f) {
  for_range(ex, n, kGrain, [&](int64_t i0, int64_t i1) {
    for (int64_t i = i0; i < i1; ++i) f(i);
  });
}
}  // namespace

void add_forward(const Exec& ex, const float* a, const float* b, float* y, int64_t n) {
  each(ex, n, [&](int64_t i) { y[i] = a[i] + b[i]; });
}

void tanh_forward(const Exec& ex, const float* x, float* y, int64_t n) {
  each(ex, n, [&](int64_t i) { y[i] = tanh_f32(x[i]); });
}

void tanh_backward(const Exec& ex, const float* dy, const float* y, float* dx, bool accumulate, int64_t n) {
  each(ex, n, [&](int64_t i) {
    const float g = dy[i] * (1.0f - y[i] * y[i]);
    dx[i] = accumulate ? dx[i] + g : g;
  });
}

void elu_forward(const Exec& ex, const float* x, float* y, int64_t n) {
  each(ex, n, [&](int64_t i) { y[i] = pick(x[i] > 0.0f, x[i], exp_f32(x[i]) - 1.0f); });
}

void elu_backward(const Exec& ex, const float* dy, const float* y, float* dx, bool accumulate, int64_t n) {
  each(ex, n, [&](int64_t i) {
    const float g = y[i] > 0.0f ? dy[i] : dy[i] * (y[i] + 1.0f);
    dx[i] = accumulate ? dx[i] + g : g;
  });
}

void dropout_forward(const Exec& ex, const float* x, const float* mask, float* y, int64_t n) {
  each(ex, n, [&](int64_t i) { y[i] = x[i] * mask[i]; });
}

void dropout_backward(const Exec& ex, const float* dy, const float* mask, float* dx, bool accumulate, int64_t n) {
  each(ex, n, [&](int64_t i) {
    const float g = dy[i] * mask[i];
    dx[i] = accumulate ? dx[i] + g : g;
  });
}

}  // namespace rc::kernels
