// Blob writer, C-array writer and blob summary (see blob_writer.hpp, docs/blob_format.md).
#include "deploy/blob_writer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "core/error.hpp"
#include "core/quote.hpp"
#include "infer/blob_format.hpp"
#include "infer/blob_view.hpp"
#include "infer/checksum.hpp"
#include "infer/reschunk_infer.h"
#include "nn/batch_norm.hpp"

namespace rc::deploy {

using namespace rc::infer;

namespace {

constexpr uint64_t align16(uint64_t v) { return (v + 15) & ~uint64_t(15); }

// The layer table's shape of (layer, role) for a configuration.
struct Layout {
  TrunkDims dims;
  bool folded;
  uint32_t roles(uint32_t layer) const { return layer_roles(dims.layout, layer, folded); }
  Shape2 shape(uint32_t layer, uint32_t role) const { return tensor_shape(dims, layer, role); }
};

std::string fmt_bytes(uint64_t b) {
  char s[64];
  std::snprintf(s, sizeof s, "%llu bytes (%.2f MiB)", static_cast<unsigned long long>(b), double(b) / 1048576.0);
  return s;
}

}  // namespace

std::string blob_tensor_name(const TrunkLayout& t, uint32_t layer, uint32_t role, bool folded) {
  char name[96];  // the longest name, "gc_block_4096.2.bn2.running_mean", is 32 characters
  const size_t length = tensor_name(t, layer, role, folded, name, sizeof name);
  return std::string(name, length);
}

namespace {

// A state entry the blob needs, checked: present, shaped `want`, finite.
const core::Tensor& state_entry(const core::Bundle& state, const std::string& name, const core::Shape& want) {
  return core::state_f32(state, name, want, "the blob");
}

// Eval-mode BatchNorm of one layer folded into y = z * scale + shift:
//   scale = weight / sqrt(running_var + eps),  shift = bias - running_mean * scale,
// each in double from the float32 state (eps the double the model computes with), rounded once.
void fold_batchnorm(const core::Bundle& state, const TrunkLayout& layout, uint32_t layer, uint32_t channels, double eps,
                    std::vector<float>* scale, std::vector<float>* shift) {
  const core::Shape want{int64_t(channels)};
  const core::Tensor& w = state_entry(state, blob_tensor_name(layout, layer, kBnWeight), want);
  const core::Tensor& b = state_entry(state, blob_tensor_name(layout, layer, kBnBias), want);
  const core::Tensor& m = state_entry(state, blob_tensor_name(layout, layer, kBnMean), want);
  const std::string var_name = blob_tensor_name(layout, layer, kBnVar);
  const core::Tensor& v = state_entry(state, var_name, want);
  scale->resize(channels);
  shift->resize(channels);
  for (uint32_t c = 0; c < channels; ++c) {
    const double denom = double(v[c]) + eps;
    if (!(denom > 0.0))
      rc::fail(state.source + ": state entry " + core::quote_untrusted(var_name, 80) + " has running_var + eps <= 0 at " +
               std::to_string(c) + ": BatchNorm cannot be folded");
    const double s = double(w[c]) / std::sqrt(denom);
    const double t = double(b[c]) - double(m[c]) * s;
    (*scale)[c] = float(s);
    (*shift)[c] = float(t);
    if (!std::isfinite((*scale)[c]) || !std::isfinite((*shift)[c]))
      rc::fail(state.source + ": folding " + core::quote_untrusted(var_name, 80) + " overflows float32 at " + std::to_string(c));
  }
}

}  // namespace

std::vector<unsigned char> make_blob(const model::Config& cfg, const core::Bundle& state, BatchNormStorage bn) {
  cfg.validate();
  const std::vector<int> lengths = cfg.chunk_lengths();
  const uint32_t n = uint32_t(lengths.size());
  const bool folded = bn == BatchNormStorage::fold;
  const Layout lay{cfg.trunk_dims(), folded};
  const TrunkLayout& layout = lay.dims.layout;
  const bool chunk_level = cfg.effective_residual_mode() == model::ResidualMode::ChunkLevel;
  if (uint32_t(cfg.num_joints) > kMaxJoints || lay.dims.t_in > kMaxFrames || lay.dims.t_out > kMaxFrames || lay.dims.hidden > kMaxHidden)
    rc::fail("blob: the configuration exceeds the inference core's limits (joints <= 1024, frames <= 4096, hidden <= 8192)");
  const uint32_t count = tensor_count(layout, folded);

  const uint64_t dir = align16(kHeaderBytes + 4ull * n);
  const uint64_t data = align16(dir + uint64_t(kDirEntryBytes) * count);
  // Offsets: tensors in canonical order, each 16-byte aligned.
  std::vector<uint64_t> offsets;
  uint64_t at = data;
  for (uint32_t layer = 0; layer < layer_count(layout); ++layer)
    for (uint32_t role = 0; role < lay.roles(layer); ++role) {
      const Shape2 shape = lay.shape(layer, role);
      offsets.push_back(at);
      at = align16(at + 4ull * shape.d0 * shape.d1);
    }
  const uint64_t total = at + kTrailerBytes;  // at is 16-aligned, so total - 8 is a multiple of 8
  std::vector<unsigned char> blob(size_t(total), 0);
  unsigned char* p = blob.data();
  std::memcpy(p, kBlobMagic, 8);
  // Unfolded blobs are version 1, byte for byte the version-1 layout and readable by version-1
  // readers; only the folded layout needs version 2.
  store_u32(p + hdr::version, folded ? kBlobVersion : kBlobVersionUnfolded);
  store_u32(p + hdr::bom, kByteOrderMark);
  store_u64(p + hdr::total_bytes, total);
  store_u32(p + hdr::joints, uint32_t(cfg.num_joints));
  store_u32(p + hdr::nodes, lay.dims.nodes);
  store_u32(p + hdr::t_in, lay.dims.t_in);
  store_u32(p + hdr::t_out, lay.dims.t_out);
  store_u32(p + hdr::hidden, lay.dims.hidden);
  store_u32(p + hdr::n_chunks, n);
  store_u32(p + hdr::flags, (cfg.use_pono ? kFlagPono : 0u) | (chunk_level ? kFlagChunkLevel : 0u) |
                                (folded ? kFlagBnFolded : 0u));
  store_u32(p + hdr::n_tensors, count);
  // The epsilons as the model computes with them: the shortest decimal of the float32 value.
  const double bn_eps = nn::decimal_of(cfg.bn_eps);
  store_u64(p + hdr::bn_eps, std::bit_cast<uint64_t>(bn_eps));
  store_u64(p + hdr::pono_eps, std::bit_cast<uint64_t>(nn::decimal_of(cfg.pono_eps)));
  store_u32(p + hdr::dir_offset, uint32_t(dir));
  store_u32(p + hdr::data_offset, uint32_t(data));
  for (uint32_t c = 0; c < n; ++c) store_u32(p + kHeaderBytes + 4 * c, uint32_t(lengths[c]));

  size_t idx = 0;
  std::vector<float> scale, shift;
  for (uint32_t layer = 0; layer < layer_count(layout); ++layer)
    for (uint32_t role = 0; role < lay.roles(layer); ++role, ++idx) {
      const Shape2 shape = lay.shape(layer, role);
      const uint32_t d0 = shape.d0, d1 = shape.d1;
      unsigned char* e = p + dir + kDirEntryBytes * idx;
      store_u32(e, layer);
      store_u32(e + 4, role);
      store_u32(e + 8, d0);
      store_u32(e + 12, d1);
      store_u64(e + 16, offsets[idx]);
      unsigned char* dst = p + offsets[idx];
      if (folded && role >= kBnScale) {
        if (role == kBnScale) fold_batchnorm(state, layout, layer, d0, bn_eps, &scale, &shift);
        const std::vector<float>& src = role == kBnScale ? scale : shift;
        for (uint32_t i = 0; i < d0; ++i) store_u32(dst + 4 * i, std::bit_cast<uint32_t>(src[i]));
        continue;
      }
      // GraphConv weight and att are matrices even when a side is 1 (hidden = 1, t_out = 1):
      // the model's [in, 1] weight is what a state dict holds.
      const bool matrix = role == kWeight || role == kAtt;
      const core::Tensor& t = state_entry(state, blob_tensor_name(layout, layer, role),
                                          matrix ? core::Shape{d0, d1} : core::Shape{d0});
      for (int64_t i = 0; i < t.numel(); ++i) store_u32(dst + 4 * i, std::bit_cast<uint32_t>(t[i]));
    }
  store_u64(p + total - kTrailerBytes, blob_checksum(p, size_t(total - kTrailerBytes)));
  return blob;
}

void check_c_identifier(const std::string& symbol) {
  bool ok = !symbol.empty() && !(symbol[0] >= '0' && symbol[0] <= '9');
  for (char c : symbol) ok = ok && ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_');
  if (!ok) rc::fail("c-array: " + core::quote_untrusted(symbol, 80) + " is not a C identifier (letters, digits, _; not starting with a digit)");
  // C23's keywords (a superset of C89-C17's) and the alternative spellings C17 still reserves.
  static const char* const kKeywords[] = {
      "alignas", "alignof", "auto", "bool", "break", "case", "char", "const", "constexpr", "continue", "default", "do",
      "double", "else", "enum", "extern", "false", "float", "for", "goto", "if", "inline", "int", "long", "nullptr",
      "register", "restrict", "return", "short", "signed", "sizeof", "static", "static_assert", "struct", "switch",
      "thread_local", "true", "typedef", "typeof", "typeof_unqual", "union", "unsigned", "void", "volatile", "while",
      "size_t"};  // size_t: the file's own #include <stddef.h> declares it
  for (const char* k : kKeywords)
    if (symbol == k) rc::fail("c-array: " + symbol + " is a C keyword (or a type the file uses), not usable as the array's name");
  // C reserves names starting with _ and a capital or a second _ (C17 7.1.3).
  if (symbol[0] == '_' && symbol.size() > 1 && (symbol[1] == '_' || (symbol[1] >= 'A' && symbol[1] <= 'Z')))
    rc::fail("c-array: " + symbol + " is reserved to the C implementation (starts with _ and a capital or a second _)");
}

std::string blob_c_array(const std::vector<unsigned char>& blob, const std::string& symbol) {
  check_c_identifier(symbol);
  std::string s;
  s.reserve(blob.size() * 5 + 512);
  s += "/* ResChunk weights blob (docs/blob_format.md), " + std::to_string(blob.size()) +
       " bytes, for reschunk_infer.h.\n   Written by `reschunk export --format c-array`; the bytes equal the .rcb file. */\n";
  s += "#include <stddef.h>\n\n";
  s += "#if defined(__GNUC__)\n__attribute__((aligned(16)))\n#endif\n";
  s += "const unsigned char " + symbol + "[" + std::to_string(blob.size()) + "] = {\n";
  char b[8];
  for (size_t i = 0; i < blob.size(); ++i) {
    std::snprintf(b, sizeof b, "%u,", unsigned(blob[i]));
    s += b;
    if (i % 20 == 19) s += '\n';
  }
  s += "\n};\nconst size_t " + symbol + "_bytes = " + std::to_string(blob.size()) + ";\n";
  return s;
}

CheckedBlob check_blob(const std::vector<unsigned char>& bytes, const std::string& where) {
  // std::copy: an empty file's vector has no data pointer, which memcpy must not be given.
  // malloc aligns to 8 bytes only on 32-bit targets, hence the offset to the next 16.
  CheckedBlob b;
  b.words.resize(bytes.size() / 8 + 3);
  unsigned char* start = reinterpret_cast<unsigned char*>(b.words.data());
  start += (16 - reinterpret_cast<uintptr_t>(start) % 16) % 16;
  std::copy(bytes.begin(), bytes.end(), start);
  const char* detail = nullptr;
  const int code = parse_blob(start, bytes.size(), &b.view, &detail);
  if (code != RC_OK) rc::fail(where + ": " + rc_error_string(code) + (detail ? std::string(": ") + detail : std::string()));
  return b;  // moving `words` keeps its buffer, so the view stays valid
}

std::string describe_blob(const std::vector<unsigned char>& bytes, const std::string& source) {
  const CheckedBlob checked = check_blob(bytes, source);
  const BlobView& v = checked.view;
  const void* blob = v.base;
  char line[256];
  std::string s = "file: " + source + "\nformat: ResChunk weights blob, version " + std::to_string(v.version) + "\n";
  std::snprintf(line, sizeof line,
                "config: joints %u, nodes %u, t_in %u, t_out %u, hidden %u, chunks %u, GC blocks per stack %u, gate %s, "
                "residual %s\n",
                v.joints, v.nodes, v.t_in, v.t_out, v.hidden, v.n_chunks, v.stack_blocks,
                (v.flags & kFlagPono) ? "pono" : "sum (no PONO)",
                (v.flags & kFlagChunkLevel) ? "chunk-level" : "frame-cumulative");
  s += line;
  s += v.folded() ? "batchnorm: folded (eval BatchNorm as y = z * scale + shift; scale = weight / sqrt(running_var + eps), "
                    "shift = bias - running_mean * scale)\n"
                  : "batchnorm: kept (weight, bias, running_mean, running_var; the model's own eval arithmetic)\n";
  s += "chunk lengths:";
  for (uint32_t c = 0; c < v.n_chunks; ++c) {
    s += ' ';
    s += std::to_string(v.chunk_length(c));
  }
  std::snprintf(line, sizeof line, "\nbn_eps %.17g, pono_eps %.17g\n", v.bn_eps, v.pono_eps);
  s += line;
  uint64_t floats = 0;
  const uint32_t layers = layer_count(v.layout());
  for (uint32_t layer = 0; layer < layers; ++layer)
    for (uint32_t role = 0; role < v.roles(layer); ++role)
      floats += uint64_t(v.tensor_dim(layer, role, 0)) * v.tensor_dim(layer, role, 1);
  std::snprintf(line, sizeof line, "tensors: %u in %u layers, %llu float32 values\n", tensor_count(v.layout(), v.folded()), layers,
                static_cast<unsigned long long>(floats));
  s += line;
  s += "blob: " + fmt_bytes(v.total_bytes) + "\n";
  std::snprintf(line, sizeof line, "checksum: %016llx (ok)\n", static_cast<unsigned long long>(v.checksum));
  s += line;
  s += "arena at batch 1: " + fmt_bytes(rc_arena_bytes(blob, bytes.size(), 1)) + "\n";
  s += "arena at batch 128: " + fmt_bytes(rc_arena_bytes(blob, bytes.size(), 128)) + "\n";
  s += "\n  layer role  shape          offset  name\n";
  for (uint32_t layer = 0; layer < layers; ++layer)
    for (uint32_t role = 0; role < v.roles(layer); ++role) {
      const uint32_t d0 = v.tensor_dim(layer, role, 0), d1 = v.tensor_dim(layer, role, 1);
      char shape[48];
      if (d1 > 1) std::snprintf(shape, sizeof shape, "[%u, %u]", d0, d1);
      else std::snprintf(shape, sizeof shape, "[%u]", d0);
      std::snprintf(line, sizeof line, "  %5u %4u  %-13s %8llu  %s\n", layer, role, shape,
                    static_cast<unsigned long long>(v.tensor_offset(layer, role)),
                    blob_tensor_name(v.layout(), layer, role, v.folded()).c_str());
      s += line;
    }
  return s;
}

}  // namespace rc::deploy
