// The heap policy of `reschunk train` and `reschunk bench` (see heap_policy.hpp).
#include "app/heap_policy.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace rc::app {

void keep_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, -1);
#endif
}

}  // namespace rc::app
