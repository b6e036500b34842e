// `reschunk bench gemm|train|infer`: speed measurements.
//
// `bench gemm` times kernels::gemm / gemm_batched (via nn::gemm) on the model's hot shapes (GraphConv
// weights H W, adjacency products A H, and the transposed products of their backward passes)
// with 1 thread and with N threads, printing one line per shape and thread count:
//   gemm m=M k=K n=N threads=T gflops=G  trans=.. batch=..
// G is 2*M*N*K*batch / best time over --reps repetitions after one warm-up call.
// `train` and `infer` are forwarded to bench_model.cpp. Nothing here checks results.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "app/bench_model.hpp"
#include "app/commands.hpp"
#include "app/flags.hpp"
#include "core/error.hpp"
#include "core/quote.hpp"
#include "core/rng.hpp"
#include "core/thread_pool.hpp"
#include "nn/pool_exec.hpp"

namespace rc::app {
namespace {

struct Shape3 {
  const char* what;
  bool trans_a, trans_b;
  int64_t m, k, n;
  int64_t batch;      // > 1: gemm_batched with a shared A (stride 0)
};

// The hot shapes of ResChunk at batch 128, 63 nodes (21 joints x 3), width 256.
const std::vector<Shape3>& hot_shapes() {
  static const std::vector<Shape3> shapes = {
      {"H W (GraphConv weight)", false, false, 128 * 63, 256, 256, 1},
      {"dH = dY W^T", false, true, 128 * 63, 256, 256, 1},
      {"dW = H^T dY", true, false, 256, 128 * 63, 256, 1},
      {"A H (adjacency, wide)", false, false, 63, 63, 128 * 256, 1},
      {"A H (adjacency, batched)", false, false, 63, 63, 256, 128},
      {"dH = A^T dY (wide)", true, false, 63, 63, 128 * 256, 1},
      {"dA = dY H^T (wide)", false, true, 63, 128 * 256, 63, 1},
  };
  return shapes;
}

double time_one(const Shape3& s, std::vector<float>& a, std::vector<float>& b, std::vector<float>& c) {
  kernels::GemmArgs g;
  g.trans_a = s.trans_a;
  g.trans_b = s.trans_b;
  g.m = s.m;
  g.n = s.n;
  g.k = s.k;
  g.a = a.data();
  g.lda = s.trans_a ? s.m : s.k;
  g.b = b.data();
  g.ldb = s.trans_b ? s.k : s.n;
  g.c = c.data();
  g.ldc = s.n;
  const auto t0 = std::chrono::steady_clock::now();
  if (s.batch > 1) {
    nn::gemm_batched(g, s.batch, 0, s.k * s.n, s.m * s.n);
  } else {
    nn::gemm(g);
  }
  const auto t1 = std::chrono::steady_clock::now();
  return std::chrono::duration<double>(t1 - t0).count();
}

int bench_gemm(const Args& args) {
  Flags flags("reschunk bench gemm");
  add_thread_flag(flags, "thread count for the multi-threaded run");
  flags.add("reps", "timed repetitions per shape (the best is reported)", "5");
  if (!flags.parse(args)) return 0;
  const int64_t reps = flags.integer("reps");
  if (reps < 1 || reps > 100000) fail("--reps must be in [1, 100000], got " + std::to_string(reps));
  const int many = core::num_threads();

  std::vector<int> thread_counts = {1};
  if (many != 1) thread_counts.push_back(many);

  core::Rng rng(1);
  for (const Shape3& s : hot_shapes()) {
    std::vector<float> a(static_cast<size_t>(s.m * s.k));
    std::vector<float> b(static_cast<size_t>(s.k * s.n * s.batch));
    std::vector<float> c(static_cast<size_t>(s.m * s.n * s.batch));
    for (auto& v : a) v = rng.uniform() - 0.5f;
    for (auto& v : b) v = rng.uniform() - 0.5f;
    for (const int t : thread_counts) {
      const core::ScopedThreads scoped(t);
      time_one(s, a, b, c);   // warm-up (page faults, pool start)
      double best = 1e300;
      for (int64_t r = 0; r < reps; ++r) best = std::min(best, time_one(s, a, b, c));
      const double flop = 2.0 * static_cast<double>(s.m) * static_cast<double>(s.n) * static_cast<double>(s.k) *
                          static_cast<double>(s.batch);
      std::printf("gemm m=%lld k=%lld n=%lld threads=%d gflops=%.2f  trans=%c%c batch=%lld  # %s\n",
                  static_cast<long long>(s.m), static_cast<long long>(s.k), static_cast<long long>(s.n), t,
                  flop / best * 1e-9, s.trans_a ? 'T' : 'N', s.trans_b ? 'T' : 'N',
                  static_cast<long long>(s.batch), s.what);
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace

int cmd_bench(const Args& args) {
  const char* usage = "usage: reschunk bench gemm|train|infer [flags]   (reschunk bench gemm --help)";
  if (args.empty()) fail(std::string("bench: missing sub-benchmark; ") + usage);
  const std::string what = args[0];
  const Args rest(args.begin() + 1, args.end());
  if (what == "gemm") return bench_gemm(rest);
  if (what == "train") return bench_train(rest);
  if (what == "infer") return bench_infer(rest);
  if (what == "--help" || what == "-h") {
    std::printf("%s\n  gemm   GEMM GFLOP/s on the model's hot shapes\n  train  one training step\n"
                "  infer  inference\n", usage);
    return 0;
  }
  fail("bench: unknown sub-benchmark " + core::quote_untrusted(what) + "; " + usage);
}

}  // namespace rc::app
