// model.h for a C-array blob (see model_header.hpp).
#include "deploy/model_header.hpp"

#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "deploy/blob_writer.hpp"
#include "infer/blob_view.hpp"
#include "infer/plan.hpp"
#include "infer/reschunk_infer.h"

namespace rc::deploy {

namespace {

size_t arena_bytes_any_target(const infer::BlobView& v, int batch, bool big_endian) {
  infer::PlanTarget any;
  any.any_gemm_block = true;
  any.pointer_bytes = 8;
  any.big_endian = big_endian;
  infer::Plan plan;
  if (!infer::make_plan(v, batch, &plan, any)) rc::fail("c-array: the blob's arena does not fit 64 bits");
  return plan.bytes;
}

// ((B) <= 1 ? a1 : (B) == 2 ? a2 : ... : a8): the arena stops growing at kSubBatch samples.
std::string arena_table(const infer::BlobView& v, bool big_endian) {
  std::string s;
  for (int b = 1; b < infer::kSubBatch; ++b)
    s += std::string(b == 1 ? "(B) <= 1" : "(B) == " + std::to_string(b)) + " ? " +
         std::to_string(arena_bytes_any_target(v, b, big_endian)) + "u : ";
  return "(" + s + std::to_string(arena_bytes_any_target(v, infer::kSubBatch, big_endian)) + "u)";
}

}  // namespace

size_t arena_bytes_any_target(const std::vector<unsigned char>& blob, int batch, bool big_endian) {
  return arena_bytes_any_target(check_blob(blob, "c-array").view, batch, big_endian);
}

std::string blob_c_header(const std::vector<unsigned char>& blob, const std::string& symbol) {
  check_c_identifier(symbol);
  const CheckedBlob checked = check_blob(blob, "c-array");
  std::string up = symbol;
  for (char& c : up) c = (c >= 'a' && c <= 'z') ? char(c - 'a' + 'A') : c;
  const std::string n = std::to_string(blob.size());
  std::string s;
  s += "/* Declarations for the ResChunk weights blob " + symbol + " (docs/blob_format.md) and the arena\n"
       "   reschunk_infer.h needs for it. Written by `reschunk export --format c-array`. */\n";
  s += "#ifndef " + up + "_H\n#define " + up + "_H\n\n#include <stddef.h>\n\n";
  s += "extern const unsigned char " + symbol + "[" + n + "];\n";
  s += "extern const size_t " + symbol + "_bytes;\n";
  s += "#define " + up + "_BYTES " + n + "u\n\n";
  s += "/* Arena bytes (at least rc_arena_bytes) for a batch of B samples on every supported target:\n"
       "   any GEMM register block, 8-byte pointers; big-endian targets add a native copy of the\n"
       "   weights. The arena stops growing at 8 samples (the core predicts 8 at a time). */\n";
  s += "#if defined(__BYTE_ORDER__) && defined(__ORDER_BIG_ENDIAN__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__\n";
  s += "#define " + up + "_ARENA_BYTES_FOR(B) " + arena_table(checked.view, true) + "\n#else\n";
  s += "#define " + up + "_ARENA_BYTES_FOR(B) " + arena_table(checked.view, false) + "\n#endif\n";
  s += "#define " + up + "_ARENA_BYTES " + up + "_ARENA_BYTES_FOR(1)\n\n#endif\n";
  return s;
}

}  // namespace rc::deploy
