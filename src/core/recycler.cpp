// The free lists behind recycled_allocate (contract: recycler.hpp). One map from block size to a
// stack of free blocks, guarded by one mutex. The map and the stacks grow during the first step
// (a new size, a deeper stack) and are reused after it; they allocate with the plain heap.
// Small requests are rounded up to a power of two (at least 64 bytes): their sizes may vary a
// little from step to step (a joint group's member list), and the waste is bounded. Larger ones
// (tensors) keep their exact size: they repeat exactly, and rounding would waste megabytes.
#include "core/recycler.hpp"

#include <bit>
#include <mutex>
#include <unordered_map>

namespace rc::core {
namespace {

struct Lists {
  std::mutex mutex;
  int scopes = 0;                                           // open RecyclingScopes
  std::unordered_map<size_t, std::vector<void*>> free;      // byte size -> free blocks
  size_t listed_bytes = 0;

  void release_all() {
    for (auto& [bytes, blocks] : free)
      for (void* p : blocks) ::operator delete(p);
    free.clear();
    listed_bytes = 0;
  }
};

thread_local int t_long_lived = 0;  // open LongLivedAllocations on this thread

// Never destroyed: blocks may be freed during static destruction, after a local static is gone.
Lists& lists() {
  static Lists* l = new Lists;
  return *l;
}

// Every block of a request of `bytes` has this size, inside a scope or not (a block may be
// allocated outside and listed inside).
size_t block_size(size_t bytes) {
  constexpr size_t kSmallest = 64, kLargestRounded = 4096;
  if (bytes <= kSmallest) return kSmallest;
  if (bytes <= kLargestRounded) return std::bit_ceil(bytes);
  return bytes;
}

}  // namespace

void* recycled_allocate(size_t request) {
  const size_t bytes = block_size(request);
  if (t_long_lived > 0) return ::operator new(bytes);
  Lists& l = lists();
  {
    std::lock_guard<std::mutex> lock(l.mutex);
    if (l.scopes > 0) {
      auto it = l.free.find(bytes);
      if (it != l.free.end() && !it->second.empty()) {
        void* p = it->second.back();
        it->second.pop_back();
        l.listed_bytes -= bytes;
        return p;
      }
    }
  }
  return ::operator new(bytes);
}

void recycled_deallocate(void* p, size_t request) noexcept {
  if (p == nullptr) return;
  const size_t bytes = block_size(request);
  Lists& l = lists();
  {
    std::lock_guard<std::mutex> lock(l.mutex);
    if (l.scopes > 0) {
      try {
        l.free[bytes].push_back(p);
        l.listed_bytes += bytes;
        return;
      } catch (...) {
        // no memory to list it: give it back to the heap below
      }
    }
  }
  ::operator delete(p);
}

RecyclingScope::RecyclingScope() {
  Lists& l = lists();
  std::lock_guard<std::mutex> lock(l.mutex);
  ++l.scopes;
}

RecyclingScope::~RecyclingScope() {
  Lists& l = lists();
  std::lock_guard<std::mutex> lock(l.mutex);
  if (--l.scopes == 0) l.release_all();
}

LongLivedAllocations::LongLivedAllocations() { ++t_long_lived; }
LongLivedAllocations::~LongLivedAllocations() { --t_long_lived; }

size_t recycled_bytes_listed() {
  Lists& l = lists();
  std::lock_guard<std::mutex> lock(l.mutex);
  return l.listed_bytes;
}

}  // namespace rc::core
