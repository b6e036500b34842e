// Counting heap calls in the test binary: malloc/calloc/realloc/free (interposed, glibc) and
// operator new/delete (replaced) are counted between start_heap_count() and stop_heap_count(),
// on every thread. The replacements live in heap_calls.cpp, once for the whole binary; under a
// sanitizer its runtime owns malloc and operator new and nothing is counted (RC_SANITIZED).
#pragma once

#include <cstddef>  // defines __GLIBC__ (tested below) on glibc systems

#if defined(__SANITIZE_ADDRESS__)
#define RC_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RC_SANITIZED 1
#endif
#endif
#if defined(__GLIBC__) && !defined(RC_SANITIZED)
#define RC_COUNT_MALLOC 1  // malloc itself is counted, not only operator new
#endif

namespace rc::testing {

void start_heap_count();
long stop_heap_count();  // heap calls since start_heap_count()

}  // namespace rc::testing
