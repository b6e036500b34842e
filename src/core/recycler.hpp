// Recycled heap blocks: free lists, one per block size, for memory whose sizes repeat step after
// step (the tensors, shapes, tape nodes and backward closures of a training step).
//
// Outside a RecyclingScope every call below is plain operator new / delete. Inside one, a freed
// block goes onto the free list of its size and the next request of that size takes it back
// (sizes up to 4 KiB are rounded up to a power of two, larger ones are exact), so once the first step has run, a second step of the same sizes finds every block it
// needs on a list and makes no heap call (tests/train/step_alloc_test.cpp counts them). Leaving
// the outermost scope returns every listed block to the heap. Blocks are interchangeable: a
// block allocated outside a scope may be recycled inside one and vice versa.
// Not done here: returning a large size that is seen once before the scope ends, per-thread
// lists (one mutex; a step makes a few thousand requests, none inside the kernels' hot loops).
// docs/memory.md "Allocation-free steady state".
#pragma once

#include <algorithm>
#include <cstddef>
#include <memory>
#include <new>
#include <utility>
#include <vector>

namespace rc::core {

void* recycled_allocate(size_t bytes);
void recycled_deallocate(void* p, size_t bytes) noexcept;

// Turns recycling on for its lifetime (nestable; the outermost one frees the lists on exit).
class RecyclingScope {
 public:
  RecyclingScope();
  ~RecyclingScope();
  RecyclingScope(const RecyclingScope&) = delete;
  RecyclingScope& operator=(const RecyclingScope&) = delete;
};

// While one lives, the calling thread's requests bypass the lists: for memory made during a step
// that outlives it (a parameter's first gradient). Taking a listed block for it would leave the
// next step one block short of that size, and that step would call the heap.
class LongLivedAllocations {
 public:
  LongLivedAllocations();
  ~LongLivedAllocations();
  LongLivedAllocations(const LongLivedAllocations&) = delete;
  LongLivedAllocations& operator=(const LongLivedAllocations&) = delete;
};

// Bytes held on the free lists now (for memory reports and tests).
size_t recycled_bytes_listed();

// A standard allocator over recycled_allocate: containers and shared objects of a step use it.
template <class T>
struct RecyclingAllocator {
  using value_type = T;
  RecyclingAllocator() noexcept = default;
  template <class U>
  RecyclingAllocator(const RecyclingAllocator<U>&) noexcept {}
  T* allocate(size_t n) {
    if (n > size_t(-1) / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(recycled_allocate(n * sizeof(T)));
  }
  void deallocate(T* p, size_t n) noexcept { recycled_deallocate(p, n * sizeof(T)); }
  template <class U>
  bool operator==(const RecyclingAllocator<U>&) const noexcept { return true; }
};

// std::vector over recycled blocks.
template <class T>
using RecycledVector = std::vector<T, RecyclingAllocator<T>>;

// make_shared whose one block (object + control block) is recycled.
template <class T, class... Args>
std::shared_ptr<T> make_recycled_shared(Args&&... args) {
  return std::allocate_shared<T>(RecyclingAllocator<T>{}, std::forward<Args>(args)...);
}

// Element-wise equality with a plain std::vector (tests compare tensor values with literals;
// C++20 derives the reversed order and !=).
template <class T>
bool operator==(const RecycledVector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
}

}  // namespace rc::core
