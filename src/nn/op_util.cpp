// Per-thread scratch buffers for the nn layer kernels (see op_util.hpp).
#include "nn/op_util.hpp"

#include <array>
#include <vector>

namespace rc::nn::detail {

float* scratch(int slot, size_t count) {
  thread_local std::array<std::vector<float>, 8> buffers;
  RC_ASSERT(slot >= 0 && slot < int(buffers.size()), "nn scratch slot out of range");
  std::vector<float>& b = buffers[size_t(slot)];
  if (b.size() < count) b.resize(count);
  return b.data();
}

}  // namespace rc::nn::detail
