// Reading a weights blob in place: validates everything rc_predict relies on (docs/blob_format.md)
// and gives the configuration, the chunk lengths and a pointer to each tensor. Never reads past
// blob_bytes, never allocates; every problem is an RC_ERR_* code (reschunk_infer.h).
#pragma once

#include <cstddef>
#include <cstdint>

#include "infer/blob_format.hpp"

namespace rc::infer {

struct BlobView {
  uint32_t version = 0;  // 1 or 2
  uint32_t joints = 0, nodes = 0, t_in = 0, t_out = 0, hidden = 0, n_chunks = 0, flags = 0;
  uint32_t stack_blocks = 0;  // GC blocks per stack, implied by the tensor count
  double bn_eps = 0.0, pono_eps = 0.0;  // the values the model computes with
  const unsigned char* base = nullptr;  // the blob
  uint64_t total_bytes = 0;             // as recorded (<= blob_bytes)
  uint64_t data_offset = 0;             // first tensor byte
  uint64_t data_bytes = 0;              // tensors and padding, up to the checksum
  uint64_t checksum = 0;

  // BatchNorm stored as scale/shift (roles kBnScale, kBnShift) instead of the four model tensors.
  bool folded() const;
  uint32_t roles(uint32_t layer) const;  // tensors of a layer: 7, 5 (folded), 3 (the last layer)
  uint32_t chunk_length(uint32_t c) const;
  // Byte offset (from the blob start) and element count of tensor (layer, role).
  uint64_t tensor_offset(uint32_t layer, uint32_t role) const;
  uint32_t tensor_dim(uint32_t layer, uint32_t role, int which) const;
  TrunkLayout layout() const { return TrunkLayout{n_chunks, stack_blocks}; }
  TrunkDims dims() const { return TrunkDims{nodes, t_in, t_out, hidden, layout()}; }
};

// 0 = valid (view filled), else an RC_ERR_* code. Checks pointer, alignment, sizes, magic,
// version, byte-order mark, checksum, configuration limits, flags the version allows, chunk
// lengths and the directory (canonical order, shapes, 16-byte aligned, ascending, inside the
// blob). detail (may be null): set to a static one-line text naming the field that is wrong
// (for RC_ERR_MALFORMED and RC_ERR_VERSION; null otherwise), for host tools' messages.
int parse_blob(const void* blob, size_t blob_bytes, BlobView* view, const char** detail = nullptr);

}  // namespace rc::infer
