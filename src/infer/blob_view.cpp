// Blob validation and in-place access (see blob_view.hpp, docs/blob_format.md).
#include "infer/blob_view.hpp"

#include <bit>
#include <cmath>
#include <cstdint>

#include "infer/blob_format.hpp"
#include "infer/checksum.hpp"
#include "infer/reschunk_infer.h"

namespace rc::infer {
namespace {

constexpr uint64_t align16(uint64_t v) { return (v + 15) & ~uint64_t(15); }

bool finite_positive(double d) { return std::isfinite(d) && d > 0.0; }

}  // namespace

bool BlobView::folded() const { return (flags & kFlagBnFolded) != 0; }

uint32_t BlobView::roles(uint32_t layer) const { return layer_roles(layout(), layer, folded()); }

uint32_t BlobView::chunk_length(uint32_t c) const { return load_u32(base + kHeaderBytes + 4 * c); }

uint64_t BlobView::tensor_offset(uint32_t layer, uint32_t role) const {
  const unsigned char* e =
      base + load_u32(base + hdr::dir_offset) + kDirEntryBytes * tensor_index(layer, role, folded());
  return load_u64(e + 16);
}

uint32_t BlobView::tensor_dim(uint32_t layer, uint32_t role, int which) const {
  const unsigned char* e =
      base + load_u32(base + hdr::dir_offset) + kDirEntryBytes * tensor_index(layer, role, folded());
  return load_u32(e + 8 + 4 * which);
}

int parse_blob(const void* blob, size_t blob_bytes, BlobView* view, const char** detail) {
  if (detail) *detail = nullptr;
  // RC_ERR_MALFORMED with the name of what is wrong.
  auto malformed = [detail](const char* what) {
    if (detail) *detail = what;
    return RC_ERR_MALFORMED;
  };
  if (!blob || !view) return RC_ERR_NULL;
  if (reinterpret_cast<uintptr_t>(blob) % kBlobAlign != 0) return RC_ERR_ALIGNMENT;
  const unsigned char* p = static_cast<const unsigned char*>(blob);
  if (blob_bytes < 16) return RC_ERR_TRUNCATED;
  for (size_t i = 0; i < 8; ++i)
    if (p[i] != kBlobMagic[i]) return RC_ERR_MAGIC;
  const uint32_t version = load_u32(p + hdr::version);
  if (version < 1 || version > kBlobVersion) {
    if (detail) *detail = "the version field (offset 8) is neither 1 nor 2";
    return RC_ERR_VERSION;
  }
  if (load_u32(p + hdr::bom) != kByteOrderMark) return RC_ERR_BYTE_ORDER;
  if (blob_bytes < kHeaderBytes + kTrailerBytes) return RC_ERR_TRUNCATED;
  const uint64_t total = load_u64(p + hdr::total_bytes);
  if (total > blob_bytes) return RC_ERR_TRUNCATED;
  if (total < kHeaderBytes + kTrailerBytes || total % 8 != 0)
    return malformed("total size (offset 16) below the header or not a multiple of 8");
  const uint64_t stored = load_u64(p + total - kTrailerBytes);
  if (blob_checksum(p, size_t(total - kTrailerBytes)) != stored) return RC_ERR_CHECKSUM;

  BlobView v;
  v.base = p;
  v.version = version;
  v.total_bytes = total;
  v.checksum = stored;
  v.joints = load_u32(p + hdr::joints);
  v.nodes = load_u32(p + hdr::nodes);
  v.t_in = load_u32(p + hdr::t_in);
  v.t_out = load_u32(p + hdr::t_out);
  v.hidden = load_u32(p + hdr::hidden);
  v.n_chunks = load_u32(p + hdr::n_chunks);
  v.flags = load_u32(p + hdr::flags);
  v.bn_eps = std::bit_cast<double>(load_u64(p + hdr::bn_eps));
  v.pono_eps = std::bit_cast<double>(load_u64(p + hdr::pono_eps));
  if (v.joints < 2 || v.joints > kMaxJoints) return malformed("joints (offset 24) outside 2..1024");
  if (v.nodes != 3 * v.joints) return malformed("nodes (offset 28) is not 3 x joints");
  if (v.t_in < 1 || v.t_in > kMaxFrames || v.t_out < 1 || v.t_out > kMaxFrames)
    return malformed("t_in or t_out (offsets 32, 36) outside 1..4096");
  if (v.hidden < 1 || v.hidden > kMaxHidden) return malformed("hidden (offset 40) outside 1..8192");
  if (v.n_chunks < 1 || v.n_chunks > v.t_out) return malformed("chunk count (offset 44) outside 1..t_out");
  if (version == 1 && (v.flags & ~kKnownFlagsV1) != 0)
    return malformed("flags (offset 48): a version-1 blob may set bits 0-1 only (bit 2, BatchNorm folded, needs version 2)");
  if ((v.flags & ~kKnownFlagsV2) != 0) return malformed("flags (offset 48): bits above 2 are set");
  if (!finite_positive(v.bn_eps) || !finite_positive(v.pono_eps))
    return malformed("bn_eps or pono_eps (offsets 56, 64) not finite and positive");
  v.stack_blocks = stack_blocks_of(load_u32(p + hdr::n_tensors), v.n_chunks, v.folded());
  if (v.stack_blocks == 0)
    return malformed(v.folded() ? "tensor count (offset 52) is not the layer table's for a folded blob (5 per layer, 3 for the last) with 1..256 GC blocks per stack"
                                : "tensor count (offset 52) is not the layer table's (7 per layer, 3 for the last) with 1..256 GC blocks per stack");

  // Chunk lengths: >= 1 each, summing to t_out; chunk-level residuals read L frames back.
  const uint64_t dir = align16(kHeaderBytes + 4ull * v.n_chunks);
  if (load_u32(p + hdr::dir_offset) != dir) return malformed("directory offset (offset 72) is not align16(80 + 4n)");
  const uint64_t data = align16(dir + uint64_t(kDirEntryBytes) * tensor_count(v.layout(), v.folded()));
  if (load_u32(p + hdr::data_offset) != data || data > total - kTrailerBytes)
    return malformed("data offset (offset 76) is not the directory's aligned end, or past the checksum");
  uint32_t sum = 0;
  for (uint32_t c = 0; c < v.n_chunks; ++c) {
    const uint32_t L = v.chunk_length(c);
    if (L < 1 || L > v.t_out) return malformed("a chunk length is outside 1..t_out");
    if ((v.flags & kFlagChunkLevel) && L > v.t_in) return malformed("a chunk length exceeds t_in (chunk-level residuals)");
    sum += L;
  }
  if (sum != v.t_out) return malformed("the chunk lengths do not sum to t_out");

  // Directory: canonical order, expected shapes, aligned, ascending, inside [data, end). Every
  // comparison is written so that nothing can wrap before it: a stored offset may be any 64-bit
  // value (2^64 - 16 included), and off + bytes is formed only once off <= end and bytes <= end - off.
  const uint64_t end = total - kTrailerBytes;
  uint64_t next = data;
  const uint32_t layers = layer_count(v.layout());
  const TrunkDims dims = v.dims();
  for (uint32_t layer = 0; layer < layers; ++layer) {
    for (uint32_t role = 0; role < v.roles(layer); ++role) {
      const unsigned char* e = p + dir + kDirEntryBytes * tensor_index(layer, role, v.folded());
      const Shape2 shape = tensor_shape(dims, layer, role);
      const uint32_t d0 = shape.d0, d1 = shape.d1;
      if (load_u32(e) != layer || load_u32(e + 4) != role)
        return malformed("a directory entry's layer or role is not the canonical order's");
      if (load_u32(e + 8) != d0 || load_u32(e + 12) != d1)
        return malformed("a directory entry's shape is not the configuration's");
      const uint64_t off = load_u64(e + 16);
      if (off % kBlobAlign != 0) return malformed("a tensor offset is not a multiple of 16");
      if (off < next) return malformed("tensor offsets overlap or do not ascend");
      // d0, d1 are the configuration's (each < 2^25 within the limits above): no wrap here
      const uint64_t bytes = 4ull * d0 * d1;
      if (off > end || bytes > end - off)
        return malformed("a directory entry's tensor offset (entry bytes 16-23) puts the tensor past the checksum");
      next = off + bytes;
    }
  }
  v.data_offset = data;
  v.data_bytes = total - kTrailerBytes - data;
  *view = v;
  return RC_OK;
}

}  // namespace rc::infer
