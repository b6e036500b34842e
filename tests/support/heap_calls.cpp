// The counting malloc/free interposers and operator new/delete replacements (see heap_calls.hpp).
#include "support/heap_calls.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_heap_calls{0};
inline void note_heap_call() {
  if (g_counting.load(std::memory_order_relaxed)) g_heap_calls.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace rc::testing {
void start_heap_count() {
  g_heap_calls = 0;
  g_counting = true;
}
long stop_heap_count() {
  g_counting = false;
  return g_heap_calls.load();
}
}  // namespace rc::testing

#if defined(RC_COUNT_MALLOC)
// glibc's own entry points, so the interposed functions can forward to them.
extern "C" void* __libc_malloc(size_t);
extern "C" void* __libc_calloc(size_t, size_t);
extern "C" void* __libc_realloc(void*, size_t);
extern "C" void __libc_free(void*);
extern "C" void* malloc(size_t n) {
  note_heap_call();
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t n, size_t m) {
  note_heap_call();
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, size_t n) {
  note_heap_call();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) {
  note_heap_call();
  __libc_free(p);
}
#endif

#if !defined(RC_SANITIZED)
void* operator new(size_t n) {
  note_heap_call();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n) {
  note_heap_call();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  note_heap_call();
  std::free(p);
}
void operator delete[](void* p) noexcept {
  note_heap_call();
  std::free(p);
}
void operator delete(void* p, size_t) noexcept {
  note_heap_call();
  std::free(p);
}
void operator delete[](void* p, size_t) noexcept {
  note_heap_call();
  std::free(p);
}
#endif
