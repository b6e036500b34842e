// Resource bounds of a model configuration: the largest value each dimension may take, and an
// estimate of the memory a model and one batch need (parameters, gradients, Adam moments, the
// activations a training step keeps for backward, or the live tensors of an inference pass).
// Config::validate() applies both, so a configuration from any source (flags, config files,
// checkpoints, bundles) is refused with a message naming the keys before anything is allocated.
// The estimate counts the large tensors of model/reschunk.cpp analytically; it is meant to be
// within a small factor of the real peak, not exact (docs/training.md "Limits").
#pragma once

#include <cstdint>
#include <string>

#include "infer/blob_format.hpp"

namespace rc::model {

struct Config;

// Per-dimension limits (far above the paper: 21-38 joints, 25 frames, width 256).
inline constexpr int kMaxJoints = 256;        // E = nj (nj - 1) edges grow quadratically
inline constexpr int kMaxFrames = 1000;       // t_in, t_out (40 s at 25 Hz)
inline constexpr int kMaxWidth = 16384;       // hidden, encoder_hidden, encoder_mlp_hidden
inline constexpr int kMaxMlpLayers = 64;      // encoder_mlp_num_layers
inline constexpr int kMaxEdgeTypes = 64;      // num_edge_types
inline constexpr int kMaxStackBlocks = int(infer::kMaxStackBlocks);  // stack_blocks, as a blob holds
inline constexpr int64_t kMaxBatch = 1 << 16; // samples per batch

struct MemoryEstimate {
  double parameters = 0;    // floats in parameters and buffers
  double model_bytes = 0;   // parameters (+ gradients and two Adam moments when training)
  double batch_bytes = 0;   // activations of one batch
  double total() const { return model_bytes + batch_bytes; }
};

MemoryEstimate estimate_memory(const Config& c, int64_t batch, bool training);

// The limit validate() compares the estimate with; 0 = no limit. The library's default is
// kDefaultMemoryLimit; the reschunk program sets the machine's physical memory or --memory-limit.
inline constexpr uint64_t kDefaultMemoryLimit = uint64_t{16} << 30;
void set_memory_limit(uint64_t bytes);
uint64_t memory_limit();

// "1.5 GiB", "340 MiB", "12 KiB".
std::string format_bytes(double bytes);

// rc::Error naming the size keys, the estimate and the limit when the estimate exceeds it.
void check_memory(const Config& c, int64_t batch, bool training);

}  // namespace rc::model
