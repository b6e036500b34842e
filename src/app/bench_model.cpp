// Placeholder for the model benchmarks (bench_model.hpp) until the model is in the tree:
// both report a clear error instead of pretending to measure anything.
#include "app/bench_model.hpp"

#include "core/error.hpp"

namespace rc::app {

int bench_train(const Args&) { rc::fail("bench train: not built yet"); }
int bench_infer(const Args&) { rc::fail("bench infer: not built yet"); }

}  // namespace rc::app
