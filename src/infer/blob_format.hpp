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

// ---- The layer table: every tensor of pred_1's trunk, in canonical (blob directory) order ----
// The trunk (paper Sec. 3.2) is a stem layer, one stack of GC blocks per chunk, the shared
// decoder's stack and its output GraphConv. A stack has `stack_blocks` GC blocks
// (z = L2(L1(h)) + h; the model's Config::stack_blocks), a block kBlockLayers GC layers
// (GraphConv + BatchNorm + tanh); the output layer has no BatchNorm. The writer, the reader, the
// core's forward and ResChunk's state visit all walk the trunk through these functions, so the
// wiring is written down here once. A blob does not store stack_blocks: its tensor count implies
// it (stack_blocks_of).
inline constexpr uint32_t kBlockLayers = 2;  // .gc1/.bn1, .gc2/.bn2 (nn::GCBlock)
inline constexpr uint32_t kMaxStackBlocks = 256;

// How many stacks the trunk has and how deep each is.
struct TrunkLayout {
  uint32_t n_chunks = 0;      // gc_block_1..n, one stack each, and the decoder's stack
  uint32_t stack_blocks = 0;  // GC blocks per stack
  constexpr uint32_t stack_layers() const { return stack_blocks * kBlockLayers; }
};

// Where a layer sits in the trunk.
enum class Place : uint32_t { kStem, kChunk, kDecoder, kOut };
struct LayerPlace {
  Place place = Place::kStem;
  uint32_t chunk = 0, block = 0, layer = 0;  // chunk: kChunk only; block, layer: kChunk and kDecoder
};

// Layers in canonical order: start_gcn; gc_block_{c+1}.b.gc{l+1} for each chunk c; the decoder's
// end_gcn_1.b.gc{l+1}; end_gcn_1.{stack_blocks}.gcn last.
constexpr uint32_t stem_layer() { return 0; }
constexpr uint32_t chunk_layer(const TrunkLayout& t, uint32_t c, uint32_t b, uint32_t l) {
  return 1 + t.stack_layers() * c + kBlockLayers * b + l;
}
constexpr uint32_t decoder_layer(const TrunkLayout& t, uint32_t b, uint32_t l) { return chunk_layer(t, t.n_chunks, b, l); }
constexpr uint32_t out_layer(const TrunkLayout& t) { return chunk_layer(t, t.n_chunks + 1, 0, 0); }
constexpr uint32_t layer_count(const TrunkLayout& t) { return out_layer(t) + 1; }
constexpr LayerPlace layer_place(const TrunkLayout& t, uint32_t layer) {
  LayerPlace p;
  if (layer == stem_layer()) return p;
  if (layer == out_layer(t)) {
    p.place = Place::kOut;
    return p;
  }
  const uint32_t stack = (layer - 1) / t.stack_layers(), i = (layer - 1) % t.stack_layers();
  p.place = stack < t.n_chunks ? Place::kChunk : Place::kDecoder;
  p.chunk = stack < t.n_chunks ? stack : 0;
  p.block = i / kBlockLayers;
  p.layer = i % kBlockLayers;
  return p;
}

// Tensor roles within a layer (a GraphConv + its BatchNorm); the output layer has the first three.
// Unfolded: 7 roles; folded (kFlagBnFolded): roles 3 and 4 are scale and shift, 5 roles.
enum Role : uint32_t { kWeight = 0, kAtt = 1, kBias = 2, kBnWeight = 3, kBnBias = 4, kBnMean = 5, kBnVar = 6 };
enum FoldedRole : uint32_t { kBnScale = 3, kBnShift = 4 };
inline constexpr uint32_t kRoles = 7;
inline constexpr uint32_t kFoldedRoles = 5;
inline constexpr uint32_t kOutRoles = 3;
constexpr uint32_t layer_roles(bool folded) { return folded ? kFoldedRoles : kRoles; }
constexpr uint32_t layer_roles(const TrunkLayout& t, uint32_t layer, bool folded) {
  return layer == out_layer(t) ? kOutRoles : layer_roles(folded);
}
constexpr uint32_t tensor_count(const TrunkLayout& t, bool folded = false) {
  return layer_roles(folded) * (layer_count(t) - 1) + kOutRoles;
}
// The stack_blocks a blob's tensor count implies for n_chunks stacks (tensor_count inverted), or
// 0 if it implies none in 1..kMaxStackBlocks. 64-bit arithmetic: any stored count is safe.
constexpr uint32_t stack_blocks_of(uint32_t n_tensors, uint32_t n_chunks, bool folded) {
  const uint64_t roles = layer_roles(folded), count = n_tensors, per_block = uint64_t(kBlockLayers) * (n_chunks + 1ull);
  if (count < kOutRoles || (count - kOutRoles) % roles != 0) return 0;
  const uint64_t hidden_layers = (count - kOutRoles) / roles;  // every layer but the output one
  if (hidden_layers < 1 || (hidden_layers - 1) % per_block != 0) return 0;
  const uint64_t blocks = (hidden_layers - 1) / per_block;
  return blocks >= 1 && blocks <= kMaxStackBlocks ? uint32_t(blocks) : 0;
}
// Directory index of (layer, role): every layer but the last has 7 entries (5 when folded).
constexpr uint32_t tensor_index(uint32_t layer, uint32_t role, bool folded = false) {
  return layer_roles(folded) * layer + role;
}

// The sizes a tensor's shape depends on.
struct TrunkDims {
  uint32_t nodes = 0, t_in = 0, t_out = 0, hidden = 0;
  TrunkLayout layout;
};
struct Shape2 {
  uint32_t d0 = 0, d1 = 1;  // d1 = 1 for vectors
};
// Shape of tensor (layer, role): GraphConv weight [in, out], att [K, K], bias [out]; BatchNorm
// (or its scale and shift) over the K*out (node, feature) columns. in = t_in for the stem, out =
// t_out for the output layer, hidden otherwise.
constexpr Shape2 tensor_shape(const TrunkDims& d, uint32_t layer, uint32_t role) {
  const uint32_t in = layer == stem_layer() ? d.t_in : d.hidden, out = layer == out_layer(d.layout) ? d.t_out : d.hidden;
  switch (role) {
    case kWeight: return {in, out};
    case kAtt: return {d.nodes, d.nodes};
    case kBias: return {out, 1};
    default: return {d.nodes * out, 1};
  }
}

// State-dict names: module, then the tensor within it.
inline constexpr const char* kStemModule = "start_gcn";   // .gcn.*, .bn1d.*
inline constexpr const char* kChunkModule = "gc_block_";  // + chunk number from 1
inline constexpr const char* kDecoderModule = "end_gcn_1";
inline constexpr const char* kGraphConvRole[kOutRoles] = {"weight", "att", "bias"};
inline constexpr const char* kBatchNormRole[kRoles - kOutRoles] = {"weight", "bias", "running_mean", "running_var"};
inline constexpr const char* kFoldedRole[kFoldedRoles - kOutRoles] = {"scale", "shift"};

// The state-dict name of tensor (layer, role), e.g. "gc_block_3.1.bn2.running_var" (folded roles
// 3, 4: "...bn2.scale", "...bn2.shift", named after their BatchNorm), into out[0..cap) with a
// NUL; returns its length, or 0 if it does not fit.
inline size_t tensor_name(const TrunkLayout& t, uint32_t layer, uint32_t role, bool folded, char* out, size_t cap) {
  size_t at = 0;
  bool fits = true;
  auto put = [&](const char* s) {
    for (; *s; ++s) {
      if (at + 1 >= cap) fits = false;
      else out[at++] = *s;
    }
  };
  auto put_number = [&](uint32_t v) {
    char digits[10];
    int k = 0;
    do digits[k++] = char('0' + v % 10), v /= 10;
    while (v);
    char one[2] = {0, 0};
    while (k) one[0] = digits[--k], put(one);
  };
  const bool bn = role >= kBnWeight;
  const LayerPlace p = layer_place(t, layer);
  switch (p.place) {
    case Place::kStem: put(kStemModule), put(bn ? ".bn1d." : ".gcn."); break;
    case Place::kOut: put(kDecoderModule), put("."), put_number(t.stack_blocks), put(".gcn."); break;
    case Place::kChunk:
    case Place::kDecoder:
      if (p.place == Place::kChunk) put(kChunkModule), put_number(p.chunk + 1);
      else put(kDecoderModule);
      put("."), put_number(p.block), put(bn ? ".bn" : ".gc"), put_number(p.layer + 1), put(".");
      break;
  }
  put(!bn ? kGraphConvRole[role] : folded ? kFoldedRole[role - kBnScale] : kBatchNormRole[role - kBnWeight]);
  if (cap > 0) out[at] = '\0';
  return fits && cap > 0 ? at : 0;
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
