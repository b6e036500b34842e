// The weights blob, versions 1 and 2 (specified in docs/blob_format.md): constants, the canonical
// tensor order and little-endian field access. Shared by the core's reader (blob_view.cpp) and
// the host-side writer (src/deploy/blob_writer.cpp), so both agree on one layout.
//
// Only what pred_1 needs is stored: the GCN trunk (start_gcn, gc_block_1..n), the shared decoder
// (end_gcn_1) and the chunk lengths. Each eval-mode BatchNorm is stored either as the model holds
// it (weight, bias, running_mean, running_var: version 1, the core computes exactly the model's
// arithmetic) or, with the version-2 flag kFlagBnFolded, folded into two tensors
//   scale = weight / sqrt(running_var + eps),  shift = bias - running_mean * scale
// so that the core computes y = z * scale + shift (the same eval BatchNorm, rounded differently).
// Freestanding: no heap, no exceptions, no library beyond <cstddef>/<cstdint>.
#pragma once

#include <cstddef>
#include <cstdint>

namespace rc::infer {

inline constexpr unsigned char kBlobMagic[8] = {'R', 'C', 'B', 'L', 'O', 'B', '\r', '\n'};
inline constexpr uint32_t kBlobVersion = 2;         // the newest version this code reads and writes
inline constexpr uint32_t kBlobVersionUnfolded = 1;  // what the writer writes when nothing is folded
inline constexpr uint32_t kByteOrderMark = 0x0A0B0C0Du;  // stored little-endian: 0D 0C 0B 0A
inline constexpr size_t kHeaderBytes = 80;               // fixed part; chunk lengths follow
inline constexpr size_t kDirEntryBytes = 24;
inline constexpr size_t kTrailerBytes = 8;               // u64 checksum
inline constexpr size_t kBlobAlign = 16;                 // tensor offsets and the blob itself

// Header field offsets (bytes from the start of the blob).
namespace hdr {
inline constexpr size_t magic = 0, version = 8, bom = 12, total_bytes = 16, joints = 24, nodes = 28,
                        t_in = 32, t_out = 36, hidden = 40, n_chunks = 44, flags = 48, n_tensors = 52,
                        bn_eps = 56, pono_eps = 64, dir_offset = 72, data_offset = 76;
}  // namespace hdr

// flags
inline constexpr uint32_t kFlagPono = 1u;        // Eq. 2 gate; clear = NoPONO (a + b)
inline constexpr uint32_t kFlagChunkLevel = 2u;  // Eq. 3 as written; clear = frame-cumulative (code)
inline constexpr uint32_t kFlagBnFolded = 4u;    // version 2: BatchNorm stored as scale and shift
inline constexpr uint32_t kKnownFlagsV1 = kFlagPono | kFlagChunkLevel;
inline constexpr uint32_t kKnownFlagsV2 = kKnownFlagsV1 | kFlagBnFolded;

// Limits the reader enforces (far above any published configuration; they keep every size
// computation inside 32 bits on 32-bit targets).
inline constexpr uint32_t kMaxJoints = 1024, kMaxFrames = 4096, kMaxHidden = 8192;

// Tensor roles within a layer (a GraphConv + its BatchNorm); end_gcn_1.3 has no BatchNorm.
// Unfolded: 7 roles; folded (kFlagBnFolded): roles 3 and 4 are scale and shift, 5 roles.
enum Role : uint32_t { kWeight = 0, kAtt = 1, kBias = 2, kBnWeight = 3, kBnBias = 4, kBnMean = 5, kBnVar = 6 };
enum FoldedRole : uint32_t { kBnScale = 3, kBnShift = 4 };
inline constexpr uint32_t kRoles = 7;
inline constexpr uint32_t kFoldedRoles = 5;
inline constexpr uint32_t kOutRoles = 3;
constexpr uint32_t layer_roles(bool folded) { return folded ? kFoldedRoles : kRoles; }

// Layers in canonical order: 0 start_gcn; 1 + 6c + 2b + l for chunk block gc_block_{c+1}.b.gc{l+1}
// (c < n, b < 3, l < 2); decoder end_gcn_1.b.gc{l+1} at 1 + 6n + 2b + l; end_gcn_1.3 last.
constexpr uint32_t layer_count(uint32_t n_chunks) { return 6 * n_chunks + 8; }
constexpr uint32_t decoder_layer(uint32_t n_chunks, uint32_t i) { return 1 + 6 * n_chunks + i; }
constexpr uint32_t out_layer(uint32_t n_chunks) { return 7 + 6 * n_chunks; }
constexpr uint32_t tensor_count(uint32_t n_chunks, bool folded = false) {
  return layer_roles(folded) * (layer_count(n_chunks) - 1) + kOutRoles;
}
// Directory index of (layer, role): every layer but the last has 7 entries (5 when folded).
constexpr uint32_t tensor_index(uint32_t layer, uint32_t role, bool folded = false) {
  return layer_roles(folded) * layer + role;
}

// Little-endian field access, the same on every host (big-endian hosts swap here).
inline uint32_t load_u32(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}
inline uint64_t load_u64(const unsigned char* p) { return uint64_t(load_u32(p)) | uint64_t(load_u32(p + 4)) << 32; }
inline void store_u32(unsigned char* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<unsigned char>(v >> (8 * i));
}
inline void store_u64(unsigned char* p, uint64_t v) {
  store_u32(p, uint32_t(v));
  store_u32(p + 4, uint32_t(v >> 32));
}

}  // namespace rc::infer
