// `reschunk bench train` and `reschunk bench infer`: timing of one training step and of
// inference for the ResChunk model (implemented with the model in bench_model.cpp).
// Both take the words after the sub-benchmark name and return the exit status.
#pragma once

#include "app/commands.hpp"

namespace rc::app {

int bench_train(const Args& args);
int bench_infer(const Args& args);

}  // namespace rc::app
