// The per-thread scratch stack behind ScratchLease (see scratch.hpp). Blocks are 64-byte
// aligned; a request that does not fit the current block moves to the next one (growing a new,
// larger block when there is none big enough), so earlier leases stay valid.
#include "nn/scratch.hpp"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/error.hpp"

namespace rc::nn {
namespace {

struct Block {
  std::unique_ptr<float[]> storage;
  float* base = nullptr;
  size_t capacity = 0;  // floats
};

struct Stack {
  std::vector<Block> blocks;
  size_t block = 0;  // current block index
  size_t used = 0;   // floats used in the current block
};

thread_local Stack t_stack;

constexpr size_t kAlign = 16;  // floats (64 bytes)

size_t round_up(size_t n) { return (n + kAlign - 1) / kAlign * kAlign; }

Block make_block(size_t floats) {
  Block b;
  b.storage.reset(new float[floats + kAlign]);
  const auto addr = reinterpret_cast<std::uintptr_t>(b.storage.get());
  b.base = b.storage.get() + ((64 - (addr & 63)) & 63) / sizeof(float);
  b.capacity = floats;
  return b;
}

}  // namespace

ScratchLease::ScratchLease(size_t floats) {
  Stack& s = t_stack;
  saved_block_ = s.block;
  saved_used_ = s.used;
  const size_t need = round_up(std::max<size_t>(floats, 1));
  if (s.blocks.empty()) s.blocks.push_back(make_block(std::max<size_t>(need, size_t(1) << 20)));
  while (s.used + need > s.blocks[s.block].capacity) {
    ++s.block;
    s.used = 0;
    if (s.block == s.blocks.size()) {
      s.blocks.push_back(make_block(std::max(need, 2 * s.blocks.back().capacity)));
    } else if (s.blocks[s.block].capacity < need) {
      s.blocks[s.block] = make_block(std::max(need, 2 * s.blocks[s.block].capacity));
    }
  }
  data_ = s.blocks[s.block].base + s.used;
  s.used += need;
}

ScratchLease::~ScratchLease() {
  t_stack.block = saved_block_;
  t_stack.used = saved_used_;
}

size_t scratch_bytes_reserved() {
  size_t n = 0;
  for (const Block& b : t_stack.blocks) n += b.capacity * sizeof(float);
  return n;
}

}  // namespace rc::nn
