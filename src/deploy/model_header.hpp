// The header `reschunk export --format c-array` writes beside the array's source (model.h for
// model.c): the array's declarations, its length, and the arena a static buffer needs.
#pragma once

#include <string>
#include <vector>

namespace rc::deploy {

// C header declaring SYMBOL and SYMBOL_bytes (blob_c_array) and defining
//   SYMBOL_BYTES                the blob's length
//   SYMBOL_ARENA_BYTES_FOR(B)   arena bytes that suffice for B samples on every supported target
//   SYMBOL_ARENA_BYTES          the same for one sample
// (upper-case SYMBOL). rc::Error if the blob is invalid or SYMBOL is not a C identifier.
std::string blob_c_header(const std::vector<unsigned char>& blob, const std::string& symbol);

// Arena bytes that suffice for `batch` samples of the blob on every target the project supports
// (the largest GEMM register block of any of them, 8-byte pointers, and on big-endian targets
// the native copy of the weights): the values SYMBOL_ARENA_BYTES_FOR gives.
size_t arena_bytes_any_target(const std::vector<unsigned char>& blob, int batch, bool big_endian);

}  // namespace rc::deploy
