// `reschunk bench train` and `reschunk bench infer`: timing of one training step and of
// inference for the ResChunk model (implemented with the model in bench_model.cpp).
// Both take the words after the sub-benchmark name and return the exit status.
#pragma once

#include <cstdint>

#include "app/commands.hpp"
#include "core/tensor.hpp"
#include "model/reschunk.hpp"

namespace rc::app {

int bench_train(const Args& args);
int bench_infer(const Args& args);
// bench infer --engine core (bench_core.cpp): rc_predict on the blob of `model`, input x.
// fold: the blob stores BatchNorm folded (version 2, export's default) or kept (version 1).
int bench_infer_core(const model::ResChunk& model, const core::Tensor& x, int64_t warmup, int64_t reps, bool fold);

}  // namespace rc::app
