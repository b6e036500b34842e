// GEMM entry points (contract: gemm.hpp): argument validation, the naive reference, and the
// cache-blocked driver that packs A and B into panels for the micro-kernel (gemm_micro.cpp).
//
// Blocking (Goto/BLIS style): C is cut into macro tiles of up to kNC columns and one or more
// kMC-row blocks; the threads take tiles (of all batch items) one at a time and split nothing
// else. A tile packs its B panel once per K block for all of its row blocks. K is cut into fixed blocks of kKC, so
// every C element is  sum over K blocks in ascending order, each block an ascending-p chain
// from the micro-kernel. Edge tiles are zero-padded to the register block and computed by the
// same kernel, so an element's arithmetic never depends on where its tile lies, on the tile
// size or on the thread count.
#include "kernels/gemm.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "kernels/gemm_micro.hpp"

namespace rc::kernels {
namespace {

using detail::kGemmMR;
using detail::kGemmNR;

constexpr int64_t kKC = 256;                 // K block: fixes the summation order (see above)
constexpr int64_t kMC = 16 * kGemmMR;        // rows of A packed per macro tile (L2)
constexpr int64_t kNC = 8 * kGemmNR;         // columns of B packed per macro tile
constexpr int64_t kTileC = int64_t(1) << 18; // most C floats of a tile with several row blocks (1 MiB)

inline float a_at(const GemmArgs& g, int64_t i, int64_t p) {
  return g.trans_a ? g.a[p * g.lda + i] : g.a[i * g.lda + p];
}
inline float b_at(const GemmArgs& g, int64_t p, int64_t j) {
  return g.trans_b ? g.b[j * g.ldb + p] : g.b[p * g.ldb + j];
}

// Packs op(A)[i0 .. i0+mc, p0 .. p0+kc) as ceil(mc/MR) panels of kc x MR (zero rows past mc).
void pack_a(const GemmArgs& g, int64_t i0, int64_t mc, int64_t p0, int64_t kc, float* dst) {
  for (int64_t r = 0; r < mc; r += kGemmMR) {
    const int64_t rows = std::min<int64_t>(kGemmMR, mc - r);
    float* panel = dst + r * kc;
    if (g.trans_a) {   // op(A)(i, p) = a[p*lda + i]: MR consecutive floats per p
      for (int64_t p = 0; p < kc; ++p) {
        const float* src = g.a + (p0 + p) * g.lda + i0 + r;
        float* out = panel + p * kGemmMR;
        for (int64_t i = 0; i < rows; ++i) out[i] = src[i];
        for (int64_t i = rows; i < kGemmMR; ++i) out[i] = 0.0f;
      }
    } else {           // op(A)(i, p) = a[i*lda + p]: one row at a time
      for (int64_t i = 0; i < rows; ++i) {
        const float* src = g.a + (i0 + r + i) * g.lda + p0;
        for (int64_t p = 0; p < kc; ++p) panel[p * kGemmMR + i] = src[p];
      }
      for (int64_t i = rows; i < kGemmMR; ++i) {
        for (int64_t p = 0; p < kc; ++p) panel[p * kGemmMR + i] = 0.0f;
      }
    }
  }
}

// Packs op(B)[p0 .. p0+kc, j0 .. j0+nc) as ceil(nc/NR) panels of kc x NR (zero columns past nc).
void pack_b(const GemmArgs& g, int64_t p0, int64_t kc, int64_t j0, int64_t nc, float* dst) {
  for (int64_t c = 0; c < nc; c += kGemmNR) {
    const int64_t cols = std::min<int64_t>(kGemmNR, nc - c);
    float* panel = dst + c * kc;
    if (!g.trans_b) {  // op(B)(p, j) = b[p*ldb + j]: NR consecutive floats per p
      for (int64_t p = 0; p < kc; ++p) {
        const float* src = g.b + (p0 + p) * g.ldb + j0 + c;
        float* out = panel + p * kGemmNR;
        if (cols == kGemmNR) {
          std::memcpy(out, src, sizeof(float) * kGemmNR);
        } else {
          for (int64_t j = 0; j < cols; ++j) out[j] = src[j];
          for (int64_t j = cols; j < kGemmNR; ++j) out[j] = 0.0f;
        }
      }
    } else {           // op(B)(p, j) = b[j*ldb + p]: one stored row per column
      for (int64_t j = 0; j < cols; ++j) {
        const float* src = g.b + (j0 + c + j) * g.ldb + p0;
        for (int64_t p = 0; p < kc; ++p) panel[p * kGemmNR + j] = src[p];
      }
      for (int64_t j = cols; j < kGemmNR; ++j) {
        for (int64_t p = 0; p < kc; ++p) panel[p * kGemmNR + j] = 0.0f;
      }
    }
  }
}

// C = beta*C (or 0) when K == 0, then the bias, with the same formulas as the naive loop.
void scale_only(const GemmArgs& g) {
  for (int64_t i = 0; i < g.m; ++i) {
    float* c = g.c + i * g.ldc;
    for (int64_t j = 0; j < g.n; ++j) {
      const float s = g.alpha * 0.0f;
      c[j] = g.beta == 0.0f ? s : s + g.beta * c[j];
      if (g.bias) c[j] += g.bias[j];
    }
  }
}

// The epilogue: c[i][j] += bias[j] over a finished rows x cols block (its last K block is in).
void add_bias(float* c, int64_t ldc, int64_t rows, int64_t cols, const float* bias) {
  for (int64_t i = 0; i < rows; ++i)
    for (int64_t j = 0; j < cols; ++j) c[i * ldc + j] += bias[j];
}

// One macro tile: rows [i0, i0+rows), columns [j0, j0+nc) of C, in row blocks of at most kMC.
// For each K block, B's panel is packed once and used by every row block -- or, for a
// non-transposed B, its full-width column panels are read in place (their rows are already
// contiguous; only a ragged last panel is packed, zero-padded). Likewise A's whole kGemmMR-row
// panels are read in place where the micro-kernels do that well (kGemmReadsARows). Each C
// element still sums the K blocks in ascending order, so neither the row-block count nor packing
// changes a result.
// `apack` holds mc * min(K, kKC) floats and `bpack` nc * min(K, kKC), 64-byte aligned.
void compute_tile(const GemmArgs& g, int64_t i0, int64_t rows_total, int64_t mc, int64_t j0, int64_t nc,
                  float* apack, float* bpack) {
  alignas(64) float edge[kGemmMR * kGemmNR];
  for (int64_t p0 = 0; p0 < g.k; p0 += kKC) {
    const int64_t kc = std::min(kKC, g.k - p0);
    const bool first = p0 == 0;
    const float* bias = p0 + kc == g.k ? g.bias : nullptr;  // added once the sum is complete
    // B read in place: the first `direct` columns of the tile (whole kGemmNR panels)
    const int64_t direct = g.trans_b ? 0 : nc / kGemmNR * kGemmNR;
    if (direct < nc) pack_b(g, p0, kc, j0 + direct, nc - direct, bpack + direct * kc);
    for (int64_t ib = i0; ib < i0 + rows_total; ib += mc) {
      const int64_t mb = std::min(mc, i0 + rows_total - ib);
      // A read in place where the micro-kernels do it well (kGemmReadsARows): the whole
      // kGemmMR-row panels of a non-transposed A (from its rows) or of a transposed A (a k step's
      // kGemmMR values are consecutive in A's row p); only a ragged last panel is packed.
      const int64_t a_direct = detail::kGemmReadsARows ? mb / kGemmMR * kGemmMR : 0;
      if (a_direct < mb) pack_a(g, ib + a_direct, mb - a_direct, p0, kc, apack + a_direct * kc);
      for (int64_t c = 0; c < nc; c += kGemmNR) {
        const int64_t cols = std::min<int64_t>(kGemmNR, nc - c);
        const bool in_place = c < direct;
        const float* bp = in_place ? g.b + p0 * g.ldb + j0 + c : bpack + c * kc;
        const int64_t ldbp = in_place ? g.ldb : kGemmNR;
        for (int64_t r = 0; r < mb; r += kGemmMR) {
          const int64_t rows = std::min<int64_t>(kGemmMR, mb - r);
          const float* ap = apack + r * kc;
          float* cblk = g.c + (ib + r) * g.ldc + j0 + c;
          // One block into dst (C itself, or the edge copy): A from its rows or from the panel.
          auto block = [&](float* dst, int64_t ldd) {
            if constexpr (detail::kGemmReadsARows) {
              if (r < a_direct) {
                if (g.trans_a)
                  detail::gemm_micro_kernel_trans_a(kc, g.a + p0 * g.lda + ib + r, g.lda, bp, ldbp, dst, ldd, g.alpha,
                                                    g.beta, first);
                else
                  detail::gemm_micro_kernel_rows(kc, g.a + (ib + r) * g.lda + p0, g.lda, bp, ldbp, dst, ldd, g.alpha,
                                                 g.beta, first);
                return;
              }
            }
            detail::gemm_micro_kernel(kc, ap, bp, ldbp, dst, ldd, g.alpha, g.beta, first);
          };
          if (rows == kGemmMR && cols == kGemmNR) {
            block(cblk, g.ldc);
            if (bias) add_bias(cblk, g.ldc, kGemmMR, kGemmNR, bias + j0 + c);
            continue;
          }
          // Edge block: same kernel on a full-size copy, only the valid part is read and written.
          const bool reads_c = !first || g.beta != 0.0f;
          for (int64_t i = 0; i < kGemmMR; ++i) {
            for (int64_t j = 0; j < kGemmNR; ++j) {
              edge[i * kGemmNR + j] = (reads_c && i < rows && j < cols) ? cblk[i * g.ldc + j] : 0.0f;
            }
          }
          block(edge, kGemmNR);
          for (int64_t i = 0; i < rows; ++i) {
            for (int64_t j = 0; j < cols; ++j) cblk[i * g.ldc + j] = edge[i * kGemmNR + j];
          }
          if (bias) add_bias(cblk, g.ldc, rows, cols, bias + j0 + c);
        }
      }
    }
  }
}

// Tile sizes for an m x n product spread over `tiles_wanted` tiles at least. Tile sizes only
// change speed (see the file comment), so they may depend on the thread count.
void choose_tiles(int64_t m, int64_t n, int64_t tiles_wanted, int64_t& mc, int64_t& nc) {
  // Equal blocks: m = 256 gives two row blocks of 135 and 121, not 144 and 112.
  auto even = [](int64_t len, int64_t most, int64_t step) {
    const int64_t blocks = (len + most - 1) / most;
    return std::min(most, ((len + blocks - 1) / blocks + step - 1) / step * step);
  };
  mc = even(m, kMC, kGemmMR);
  nc = even(n, kNC, kGemmNR);
  auto count = [&] { return ((m + mc - 1) / mc) * ((n + nc - 1) / nc); };
  while (count() < tiles_wanted) {
    if (nc > kGemmNR && (nc >= mc || mc <= kGemmMR)) {
      nc = std::max<int64_t>(kGemmNR, (nc / 2 + kGemmNR - 1) / kGemmNR * kGemmNR);
    } else if (mc > kGemmMR) {
      mc = std::max<int64_t>(kGemmMR, (mc / 2 + kGemmMR - 1) / kGemmMR * kGemmMR);
    } else {
      break;
    }
  }
}

// Packing floats of a tile of at most mc x nc (multiples of the register block), plus the slack
// that 64-byte aligning the start may take.
int64_t pack_floats(int64_t mc, int64_t nc, int64_t k) { return (mc + nc) * std::min(k, kKC) + 16; }

float* aligned_pack(const Exec& ex, int64_t floats) {
  float* p = ex.thread_scratch(ex.self, size_t(floats));
  const auto addr = reinterpret_cast<std::uintptr_t>(p);
  return p + ((64 - (addr & 63)) & 63) / sizeof(float);
}

void run_batched(const Exec& ex, const GemmArgs& g, int64_t count, int64_t stride_a, int64_t stride_b,
                 int64_t stride_c) {
  if (g.m == 0 || g.n == 0 || count == 0) return;
  if (g.k == 0) {
    for (int64_t b = 0; b < count; ++b) {
      GemmArgs gi = g;
      gi.c = g.c + b * stride_c;
      scale_only(gi);
    }
    return;
  }
  const int threads = ex.run_each ? ex.threads : 1;
  const double flops = 2.0 * static_cast<double>(g.m) * static_cast<double>(g.n) *
                       static_cast<double>(g.k) * static_cast<double>(count);
  // Below ~20 MFLOP (~0.15 ms on one core) waking the pool costs about what it saves (measured on
  // batch-1 inference, whose GEMMs are 8 MFLOP: 2 threads were slower than 1 at a 4 MFLOP cut-off).
  const bool parallel = threads > 1 && flops >= 2e7;
  int64_t mc = 0, nc = 0;
  // One tile per thread at least, not more: a product with few tiles has a long K, and each
  // further cut re-reads or re-packs an operand for all of K (dA = dY H^T, 63 x 32768 x 63, ran at
  // 115 GFLOP/s on 2 threads as 4 tiles, whose B panels were packed twice, and 150 as 2).
  const int64_t per_item_wanted = parallel ? (threads + count - 1) / count : 1;
  choose_tiles(g.m, g.n, per_item_wanted, mc, nc);
  const int64_t blocks_m = (g.m + mc - 1) / mc, tiles_n = (g.n + nc - 1) / nc;
  // Row blocks per tile: as many as keep at least per_item_wanted tiles and the tile's C within
  // kTileC floats (B's panel is packed once per tile and K block, see compute_tile).
  const int64_t by_count = std::max<int64_t>(1, blocks_m * tiles_n / std::max<int64_t>(per_item_wanted, 1));
  const int64_t by_size = std::max<int64_t>(1, kTileC / (mc * nc));
  const int64_t tile_rows = mc * std::min({by_count, by_size, blocks_m});
  const int64_t tiles_m = (g.m + tile_rows - 1) / tile_rows;
  const int64_t per_item = tiles_m * tiles_n;
  const int64_t kc_most = std::min(g.k, kKC);
  auto body = [&](int64_t t0, int64_t t1) {
    float* apack = aligned_pack(ex, pack_floats(mc, nc, g.k));
    float* bpack = apack + mc * kc_most;
    for (int64_t t = t0; t < t1; ++t) {
      const int64_t item = t / per_item, tile = t % per_item;
      GemmArgs gi = g;
      gi.a = g.a + item * stride_a;
      gi.b = g.b + item * stride_b;
      gi.c = g.c + item * stride_c;
      const int64_t i0 = (tile / tiles_n) * tile_rows, j0 = (tile % tiles_n) * nc;
      compute_tile(gi, i0, std::min(tile_rows, g.m - i0), mc, j0, std::min(nc, g.n - j0), apack, bpack);
    }
  };
  const int64_t total = count * per_item;
  if (!parallel) {
    body(0, total);
    return;
  }
  // Tiles are handed out one at a time (Exec::run_each). Each tile is computed whole by one
  // thread, so the results do not depend on which thread took it.
  using Body = decltype(body);
  ex.run_each(ex.self, total, [](void* ctx, int64_t t0, int64_t t1) { (*static_cast<Body*>(ctx))(t0, t1); }, &body);
}

}  // namespace

const char* gemm_error_text(GemmError e) {
  switch (e) {
    case GemmError::Ok: return "ok";
    case GemmError::NegativeDim: return "negative dimension";
    case GemmError::NullA: return "A is null";
    case GemmError::SmallLda: return "lda is smaller than A's row length";
    case GemmError::NullB: return "B is null";
    case GemmError::SmallLdb: return "ldb is smaller than B's row length";
    case GemmError::NullC: return "C is null";
    case GemmError::SmallLdc: return "ldc is smaller than n";
    case GemmError::NegativeCount: return "negative batch count";
    case GemmError::NegativeStride: return "negative operand stride";
    case GemmError::OverlappingC: return "stride_c makes the C matrices overlap (need >= m*ldc)";
  }
  return "unknown gemm error";
}

GemmError gemm_check(const GemmArgs& g, int64_t count, int64_t stride_a, int64_t stride_b, int64_t stride_c) {
  if (g.m < 0 || g.n < 0 || g.k < 0) return GemmError::NegativeDim;
  const int64_t a_rows = g.trans_a ? g.k : g.m, a_cols = g.trans_a ? g.m : g.k;
  const int64_t b_rows = g.trans_b ? g.n : g.k, b_cols = g.trans_b ? g.k : g.n;
  if (a_rows > 0 && a_cols > 0) {
    if (g.a == nullptr) return GemmError::NullA;
    if (g.lda < a_cols) return GemmError::SmallLda;
  }
  if (b_rows > 0 && b_cols > 0) {
    if (g.b == nullptr) return GemmError::NullB;
    if (g.ldb < b_cols) return GemmError::SmallLdb;
  }
  if (g.m > 0 && g.n > 0) {
    if (g.c == nullptr) return GemmError::NullC;
    if (g.ldc < g.n) return GemmError::SmallLdc;
  }
  if (count < 0) return GemmError::NegativeCount;
  if (stride_a < 0 || stride_b < 0) return GemmError::NegativeStride;
  if (count > 1 && stride_c < g.m * g.ldc && g.m > 0 && g.n > 0) return GemmError::OverlappingC;
  return GemmError::Ok;
}

namespace {
// choose_tiles gives mc <= min(m, kMC) and nc <= min(n, kNC) rounded up to the register block
// (kMC = 16 MR and kNC = 8 NR are multiples of it), whatever the thread count.
size_t scratch_floats_for_block(int64_t m, int64_t n, int64_t k, int64_t mr, int64_t nr) {
  if (m <= 0 || n <= 0 || k <= 0) return 0;  // no product: no packing
  auto up = [](int64_t v, int64_t step) { return (v + step - 1) / step * step; };
  return size_t(pack_floats(up(std::min(m, 16 * mr), mr), up(std::min(n, 8 * nr), nr), k));
}
static_assert(kMC == 16 * kGemmMR && kNC == 8 * kGemmNR, "scratch_floats_for_block repeats the tile limits");
}  // namespace

size_t gemm_scratch_floats(int64_t m, int64_t n, int64_t k) {
  return scratch_floats_for_block(m, n, k, kGemmMR, kGemmNR);
}

size_t gemm_scratch_floats_any_target(int64_t m, int64_t n, int64_t k) {
  size_t most = 0;
  for (const detail::GemmBlock& b : detail::kGemmBlocks) most = std::max(most, scratch_floats_for_block(m, n, k, b.mr, b.nr));
  return most;
}

void gemm_naive(const GemmArgs& g) {
  for (int64_t i = 0; i < g.m; ++i) {
    for (int64_t j = 0; j < g.n; ++j) {
      float acc = 0.0f;
      for (int64_t p = 0; p < g.k; ++p) acc += a_at(g, i, p) * b_at(g, p, j);
      float* c = g.c + i * g.ldc + j;
      const float s = g.alpha * acc;
      *c = g.beta == 0.0f ? s : s + g.beta * *c;
      if (g.bias) *c += g.bias[j];
    }
  }
}

void gemm(const Exec& ex, const GemmArgs& args) { run_batched(ex, args, 1, 0, 0, 0); }

void gemm_batched(const Exec& ex, const GemmArgs& args, int64_t count, int64_t stride_a, int64_t stride_b,
                  int64_t stride_c) {
  run_batched(ex, args, count, stride_a, stride_b, stride_c);
}

}  // namespace rc::kernels
