// How the programs that train or time the model ask the C heap to behave: keep freed memory.
// The tape allocates activations afresh every step; returning gigabytes to the OS after each
// step (trim, or munmap of large blocks) means mapping and zero-faulting them again in the next.
#pragma once

namespace rc::app {

// glibc: serve every allocation from the heap (no mmap) and never trim it. Elsewhere a no-op.
void keep_freed_memory();

}  // namespace rc::app
