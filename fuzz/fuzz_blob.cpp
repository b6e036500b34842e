// libFuzzer harness: the inference core's weights blob reader (infer/reschunk_infer.h: rc_blob_info,
// rc_arena_bytes, rc_predict; docs/blob_format.md) and the host-side summary of `reschunk inspect
// M.rcb` (deploy::describe_blob). The first byte selects the mode, the rest is the blob:
//   bit 0     reseal: the header's total size and the checksum are rewritten to fit the bytes,
//             so mutations get past the checksum to the configuration and directory checks
//   bits 1-2  batch 1..4
// An error code is the correct rejection of a bad blob; a crash, a sanitizer report, an escaping
// exception other than rc::Error or a broken property below is a finding. Properties: the three
// functions agree on the code; on any error y is not written; a valid blob predicts with exactly
// rc_arena_bytes() bytes and refuses one byte less, refuses a non-finite x, batch 0 and a
// truncated length; the result does not depend on the arena's address or previous contents; a
// valid blob whose configuration a model::Config can express is written again by the project's
// writer (deploy::make_blob), which must give a blob with the same configuration, chunk lengths
// and tensor bits that predicts the same bits. Blobs of both layouts are read (version 1, and
// version 2 with BatchNorm folded into scale/shift); the round trip covers the unfolded layout
// only, since a folded blob no longer holds the state the writer folds from, and the writer
// writes it as version 1 whatever version the unfolded blob it read said.
// Mutations are structure-aware (blob_mutator.hpp): header and directory fields get boundary
// values and the checksum is recomputed after each, so every mutation reaches the field checks.
#include <bit>
#include <cmath>
#include <limits>
#include <vector>

#include "core/bundle.hpp"
#include "deploy/blob_writer.hpp"
#include "blob_mutator.hpp"
#include "fuzz_common.hpp"
#include "infer/blob_format.hpp"
#include "infer/blob_view.hpp"
#include "infer/checksum.hpp"
#include "infer/reschunk_infer.h"
#include "model/config.hpp"
#include "nn/batch_norm.hpp"

namespace {

using namespace rc::infer;

// Arenas above this are not allocated (the fuzzer's inputs are a few KB; the plan scales with them).
constexpr size_t kMaxArena = size_t{64} << 20;

// 16-byte aligned bytes, with `lead` extra bytes in front (an arena at another address).
struct Aligned {
  std::vector<uint64_t> words;
  size_t bytes = 0, lead = 0;
  Aligned(size_t n, size_t lead_bytes = 0) : words((n + lead_bytes + 15) / 8 + 2, 0), bytes(n), lead(lead_bytes) {}
  unsigned char* data() {
    const auto p = reinterpret_cast<uintptr_t>(words.data());
    return reinterpret_cast<unsigned char*>(words.data()) + (16 - p % 16) % 16 + lead;
  }
  void fill(unsigned char v) { std::memset(data(), v, bytes); }
};

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

bool untouched(const std::vector<float>& y, float sentinel) {
  for (float v : y)
    if (std::memcmp(&v, &sentinel, sizeof v) != 0) return false;
  return true;
}

// Deterministic finite input [batch, nodes, t_in].
std::vector<float> make_x(const rc_info& info, int batch) {
  std::vector<float> x(size_t(batch) * size_t(info.nodes) * size_t(info.t_in));
  for (size_t i = 0; i < x.size(); ++i) x[i] = float(int(i % 13) - 6) * 0.0625f;
  return x;
}

// Predicts with an arena of exactly rc_arena_bytes(), checking the properties of a valid blob.
std::vector<float> predict_checked(const unsigned char* blob, size_t n, const rc_info& info, int batch) {
  const size_t need = rc_arena_bytes(blob, n, batch);
  if (need == 0) rc::fuzz::finding("rc_arena_bytes is 0 for a valid blob and batch >= 1");
  if (need > kMaxArena) return {};
  const std::vector<float> x = make_x(info, batch);
  const size_t y_count = size_t(batch) * size_t(info.nodes) * size_t(info.t_out);
  constexpr float kSentinel = 12345.0f;
  std::vector<float> y(y_count, kSentinel);

  Aligned arena(need);
  if (rc_predict(blob, n, arena.data(), need - 1, x.data(), batch, y.data()) != RC_ERR_ARENA_SMALL)
    rc::fuzz::finding("an arena one byte below rc_arena_bytes was not refused");
  if (!untouched(y, kSentinel)) rc::fuzz::finding("y written although the arena was refused");
  if (rc_predict(blob, n, arena.data(), need, x.data(), 0, y.data()) != RC_ERR_BATCH || rc_arena_bytes(blob, n, 0) != 0)
    rc::fuzz::finding("batch 0 was not refused");
  std::vector<float> bad_x = x;
  bad_x[bad_x.size() / 2] = std::numeric_limits<float>::quiet_NaN();
  if (rc_predict(blob, n, arena.data(), need, bad_x.data(), batch, y.data()) != RC_ERR_INPUT)
    rc::fuzz::finding("a NaN in x was not refused");
  if (!untouched(y, kSentinel)) rc::fuzz::finding("y written although x was refused");
  const uint64_t total = load_u64(blob + hdr::total_bytes);
  if (rc_predict(blob, size_t(total - 1), arena.data(), need, x.data(), batch, y.data()) != RC_ERR_TRUNCATED)
    rc::fuzz::finding("a length one byte below the recorded size was not refused as truncated");

  arena.fill(0xA5);
  if (rc_predict(blob, n, arena.data(), need, x.data(), batch, y.data()) != RC_OK)
    rc::fuzz::finding("rc_predict refused a blob rc_blob_info accepted");
  // Another address (16 bytes further) and other previous contents: the same bits.
  Aligned other(need, 16);
  other.fill(0x00);
  std::vector<float> y2(y_count, kSentinel);
  if (rc_predict(blob, n, other.data(), need, x.data(), batch, y2.data()) != RC_OK || !same_bits(y, y2))
    rc::fuzz::finding("the prediction depends on the arena's address or previous contents");
  return y;
}

// A model::Config describing the blob, if one can: t_in = t_out, the chunk rule's lengths and
// epsilons that are float32 values written as the model computes with them.
bool config_of(const BlobView& v, rc::model::Config* cfg) {
  rc::model::Config c;
  c.num_joints = int(v.joints);
  c.t_in = int(v.t_in);
  c.t_out = int(v.t_out);
  c.hidden = int(v.hidden);
  c.n_chunks = int(v.n_chunks);
  c.encoder_hidden = c.encoder_mlp_hidden = 1;
  c.encoder_mlp_num_layers = 2;
  c.n_groups = 1;
  c.stack_blocks = int(v.stack_blocks);
  c.use_pono = (v.flags & kFlagPono) != 0;
  if (v.flags & kFlagChunkLevel) c.residual_mode = rc::model::ResidualMode::ChunkLevel;
  constexpr double kFloatMax = std::numeric_limits<float>::max();
  if (c.t_in != c.t_out || !(v.bn_eps <= kFloatMax) || !(v.pono_eps <= kFloatMax)) return false;
  c.bn_eps = float(v.bn_eps);
  c.pono_eps = float(v.pono_eps);
  if (std::bit_cast<uint64_t>(rc::nn::decimal_of(c.bn_eps)) != std::bit_cast<uint64_t>(v.bn_eps) ||
      std::bit_cast<uint64_t>(rc::nn::decimal_of(c.pono_eps)) != std::bit_cast<uint64_t>(v.pono_eps))
    return false;
  const std::vector<int> lengths = c.chunk_lengths();
  for (uint32_t k = 0; k < v.n_chunks; ++k)
    if (uint32_t(lengths[k]) != v.chunk_length(k)) return false;
  *cfg = c;
  return true;
}

// The blob's tensors as a state dict under the reference names (the writer's input).
rc::core::Bundle state_of(const BlobView& v) {
  rc::core::Bundle state;
  state.source = "fuzz.rcb";
  const uint32_t layers = layer_count(v.layout());
  for (uint32_t layer = 0; layer < layers; ++layer)
    for (uint32_t role = 0; role < v.roles(layer); ++role) {
      const uint32_t d0 = v.tensor_dim(layer, role, 0), d1 = v.tensor_dim(layer, role, 1);
      const bool matrix = role == kWeight || role == kAtt;  // as the model holds them: [in, out], [K, K]
      rc::core::Tensor t(matrix ? rc::core::Shape{d0, d1} : rc::core::Shape{d0});
      const unsigned char* src = v.base + v.tensor_offset(layer, role);
      for (int64_t i = 0; i < t.numel(); ++i) t[i] = std::bit_cast<float>(load_u32(src + 4 * i));
      state.set(rc::deploy::blob_tensor_name(v.layout(), layer, role), std::move(t));
    }
  return state;
}

void check_round_trip(const BlobView& v, const rc_info& info, int batch, const std::vector<float>& y) {
  rc::model::Config cfg;
  if (v.folded() || !config_of(v, &cfg)) return;
  std::vector<unsigned char> again;
  try {
    again = rc::deploy::make_blob(cfg, state_of(v));
  } catch (const rc::Error&) {
    return;  // non-finite weights or a configuration the model refuses (its own limits)
  }
  Aligned w(again.size());
  std::memcpy(w.data(), again.data(), again.size());
  BlobView u;
  if (parse_blob(w.data(), w.bytes, &u) != RC_OK) rc::fuzz::finding("make_blob wrote a blob the reader refuses");
  // The writer writes an unfolded blob as version 1 (a version-2 blob may be unfolded too).
  if (u.version != kBlobVersionUnfolded || u.joints != v.joints || u.t_in != v.t_in || u.t_out != v.t_out || u.hidden != v.hidden ||
      u.n_chunks != v.n_chunks || u.stack_blocks != v.stack_blocks || u.flags != v.flags || std::bit_cast<uint64_t>(u.bn_eps) != std::bit_cast<uint64_t>(v.bn_eps) ||
      std::bit_cast<uint64_t>(u.pono_eps) != std::bit_cast<uint64_t>(v.pono_eps))
    rc::fuzz::finding("blob round trip changed the configuration");
  for (uint32_t k = 0; k < v.n_chunks; ++k)
    if (u.chunk_length(k) != v.chunk_length(k)) rc::fuzz::finding("blob round trip changed the chunk lengths");
  const uint32_t layers = layer_count(v.layout());
  for (uint32_t layer = 0; layer < layers; ++layer)
    for (uint32_t role = 0; role < v.roles(layer); ++role) {
      const size_t bytes = size_t(4) * v.tensor_dim(layer, role, 0) * v.tensor_dim(layer, role, 1);
      if (std::memcmp(v.base + v.tensor_offset(layer, role), u.base + u.tensor_offset(layer, role), bytes) != 0)
        rc::fuzz::finding("blob round trip changed the tensor " + rc::deploy::blob_tensor_name(v.layout(), layer, role));
    }
  if (!y.empty() && !same_bits(predict_checked(w.data(), w.bytes, info, batch), y))
    rc::fuzz::finding("the rewritten blob predicts other bits");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  rc::fuzz::limit_models();
  return 0;
}

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  return rc::fuzz::mutate_blob_input(data, size, max_size, seed);
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const unsigned mode = data[0];
  const int batch = 1 + int((mode >> 1) & 3);
  Aligned blob(size - 1);
  std::memcpy(blob.data(), data + 1, size - 1);
  const size_t n = blob.bytes;
  unsigned char* p = blob.data();
  if ((mode & 1) != 0 && n >= kHeaderBytes + kTrailerBytes) {
    const uint64_t total = n & ~size_t(7);
    store_u64(p + hdr::total_bytes, total);
    store_u64(p + total - kTrailerBytes, blob_checksum(p, size_t(total - kTrailerBytes)));
  }

  rc_info info{-1, -1, -1, -1, -1, -1};
  const int code = rc_blob_info(p, n, &info);
  if (code < 0 || code >= RC_ERR_COUNT) rc::fuzz::finding("rc_blob_info returned an unknown code");
  if (rc_error_string(code) == nullptr) rc::fuzz::finding("rc_error_string returned NULL");
  const std::vector<unsigned char> bytes(p, p + n);
  if (code != RC_OK) {
    if (info.joints != -1) rc::fuzz::finding("rc_blob_info wrote info for a refused blob");
    if (rc_arena_bytes(p, n, batch) != 0) rc::fuzz::finding("rc_arena_bytes is not 0 for a refused blob");
    Aligned arena(4096);
    std::vector<float> x(64, 0.5f), y(64, 12345.0f);
    const int again = rc_predict(p, n, arena.data(), arena.bytes, x.data(), 1, y.data());
    if (again != code) rc::fuzz::finding("rc_predict and rc_blob_info disagree on a refused blob");
    if (!untouched(y, 12345.0f)) rc::fuzz::finding("y written for a refused blob");
    return rc::fuzz::run([&] {
      (void)rc::deploy::describe_blob(bytes, "fuzz.rcb");
      rc::fuzz::finding("describe_blob accepted a blob the core refuses");
    });
  }

  BlobView v;
  if (parse_blob(p, n, &v) != RC_OK) rc::fuzz::finding("parse_blob disagrees with rc_blob_info");
  if (info.joints < 2 || info.nodes != 3 * info.joints || info.t_in < 1 || info.t_out < 1 || info.hidden < 1 ||
      info.n_chunks < 1 || info.n_chunks > info.t_out)
    rc::fuzz::finding("rc_blob_info accepted a configuration outside the format's ranges");
  // The same bytes one byte off the 16-byte alignment.
  Aligned shifted(n, 1);
  std::memcpy(shifted.data(), p, n);
  if (rc_blob_info(shifted.data(), n, &info) != RC_ERR_ALIGNMENT) rc::fuzz::finding("a misaligned blob was not refused");

  const std::vector<float> y = predict_checked(p, n, info, batch);
  return rc::fuzz::run([&] {
    try {
      (void)rc::deploy::describe_blob(bytes, "fuzz.rcb");
    } catch (const rc::Error& e) {
      rc::fuzz::finding(std::string("describe_blob refused a blob the core accepts: ") + e.what());
    }
    check_round_trip(v, info, batch, y);
  });
}
