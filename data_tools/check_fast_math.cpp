// Exhaustive error scan of src/kernels/fast_math.hpp against double-precision libm: every float
// of each range (about 9e9 evaluations, several minutes). Build and run from the repository root:
//   g++ -std=c++20 -O2 -ffp-contract=off -Isrc -Itests data_tools/check_fast_math.cpp -o build/check_fast_math
//   build/check_fast_math
// The figures it prints are the bounds stated in fast_math.hpp and docs/numerics.md, which
// tests/kernels/fast_math_test.cpp holds on a sample.
#include <cmath>
#include <cstdio>
#include <limits>

#include "kernels/fast_math.hpp"
#include "support/ulp.hpp"

namespace {

using rc::test::ulp_error;

template <class F, class R>
void scan(const char* name, float lo, float hi, F f, R ref) {
  double worst = 0.0;
  float worst_at = lo;
  long count = 0;
  for (float x = lo; x < hi; x = std::nextafter(x, hi), ++count) {
    const double e = ulp_error(f(x), ref(double(x)));
    if (e > worst) worst = e, worst_at = x;
  }
  std::printf("%-12s [%g, %g)  %ld floats  max %.5f ulp at %.9g\n", name, lo, hi, count, worst, worst_at);
}

}  // namespace

int main() {
  using namespace rc::kernels;
  const auto exp_ref = [](double x) { return std::exp(x); };
  const auto tanh_ref = [](double x) { return std::tanh(x); };
  scan("exp_f32", -87.3f, 88.7f, exp_f32, exp_ref);
  scan("exp_f32 sub", -104.0f, -87.3f, exp_f32, exp_ref);
  scan("tanh_f32", -12.0f, 12.0f, tanh_f32, tanh_ref);
  scan("sigmoid_f32", -80.0f, 20.0f, sigmoid_f32, [](double x) { return 1.0 / (1.0 + std::exp(-x)); });
  scan("libm tanhf", -12.0f, 12.0f, [](float x) { return std::tanh(x); }, tanh_ref);
  return 0;
}
