// Temporary float buffers for one op call (kernel scratch, backward temporaries) from a
// per-thread stack: a ScratchLease takes the next free region and gives it back when it goes out
// of scope, last taken first released. Nested or consecutive ops therefore never share a region
// by accident (no numbered slots), and a steady-state step allocates nothing: the stack keeps the
// blocks it grew. Contents are garbage on entry.
#pragma once

#include <cstddef>

namespace rc::nn {

class ScratchLease {
 public:
  explicit ScratchLease(size_t floats);
  ~ScratchLease();
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;
  float* data() const { return data_; }
  double* doubles() const { return reinterpret_cast<double*>(data_); }  // the region as doubles (floats / 2)

 private:
  float* data_;
  size_t saved_block_, saved_used_;
};

// Bytes the calling thread's scratch stack holds (for memory reports and tests).
size_t scratch_bytes_reserved();

}  // namespace rc::nn
