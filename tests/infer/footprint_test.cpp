// Footprint of the inference core, measured (docs/inference.md "Footprint"):
//  * no heap call inside rc_predict: malloc/calloc/realloc/free (interposed, glibc) and
//    operator new/delete (replaced) are counted around the call (support/heap_calls.hpp);
//  * peak stack of rc_predict: the call runs on a thread whose stack is a painted buffer; the
//    deepest overwritten byte gives the stack used;
//  * blob and arena bytes, and the peak stack, of the paper H3.6M and CMU configurations, with
//    BatchNorm kept (version 1) and folded (version 2, which must fit the 20 MB shipping limit).
// Each test prints its figures (`[footprint] ...`) for the docs table.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#if defined(__linux__)
#include <pthread.h>
#endif

#include "core/rng.hpp"
#include "io/tns.hpp"
#include "deploy/blob_writer.hpp"
#include "infer/reschunk_infer.h"
#include "infer_test_util.hpp"
#include "model/reschunk.hpp"
#include "support/heap_calls.hpp"
#include "support/paths.hpp"

namespace rc::infer {
namespace {

using testing::Aligned;

struct Case {
  explicit Case(deploy::BatchNormStorage bn = deploy::BatchNormStorage::fold) : bm{bundle, "after.", bn}, blob{bm.blob} {}
  core::Bundle bundle = io::read_tns(rc::testing::golden_dir() + "/h36m_real_j21_t6_n2.tns");
  testing::BundleModel bm;
  Aligned blob;
  const core::Tensor& x = bundle.f32("x");
};

TEST(InferFootprint, PredictMakesNoHeapCall) {
#if defined(RC_SANITIZED)
  GTEST_SKIP() << "the sanitizer runtime owns malloc and operator new; counted in the plain builds";
#else
  for (const deploy::BatchNormStorage bn : {deploy::BatchNormStorage::keep, deploy::BatchNormStorage::fold}) {
  Case c(bn);
  const int batch = int(c.x.dim(0));
  Aligned arena(rc_arena_bytes(c.blob.data(), c.blob.bytes, batch));
  std::vector<float> y(size_t(c.x.numel()));
  // The counters see heap calls: one deliberate allocation is counted.
  rc::testing::start_heap_count();
  void* volatile probe = std::malloc(16);
  std::free(probe);
  int* volatile probe2 = new int(3);
  delete probe2;
  const long probe_calls = rc::testing::stop_heap_count();
#if defined(RC_COUNT_MALLOC)
  ASSERT_GE(probe_calls, 4) << "malloc/free and new/delete must be counted";
#else
  ASSERT_GE(probe_calls, 2) << "new/delete must be counted";
#endif
  rc::testing::start_heap_count();
  const int rc = rc_predict(c.blob.data(), c.blob.bytes, arena.data(), arena.bytes, c.x.data(), batch, y.data());
  rc_info info;
  const int rc2 = rc_blob_info(c.blob.data(), c.blob.bytes, &info);
  const size_t bytes = rc_arena_bytes(c.blob.data(), c.blob.bytes, batch);
  const long heap_calls = rc::testing::stop_heap_count();
  ASSERT_EQ(rc, RC_OK);
  ASSERT_EQ(rc2, RC_OK);
  ASSERT_GT(bytes, 0u);
  EXPECT_EQ(heap_calls, 0) << "rc_predict / rc_blob_info / rc_arena_bytes called the heap";
  std::printf("[footprint] heap calls in rc_predict (batch %d, 21 joints, BatchNorm %s): %ld\n", batch,
              bn == deploy::BatchNormStorage::fold ? "folded" : "kept", heap_calls);
  }
#endif
}

#if defined(__linux__) && !defined(RC_SANITIZED)
#define RC_PAINT_STACK 1
constexpr unsigned char kPaint = 0xA5;
struct StackRun {
  const unsigned char* blob;
  size_t blob_bytes;
  void* arena;
  size_t arena_bytes;
  const float* x;
  float* y;
  int rc;
};
void* run_predict(void* arg) {
  StackRun* r = static_cast<StackRun*>(arg);
  r->rc = rc_predict(r->blob, r->blob_bytes, r->arena, r->arena_bytes, r->x, 1, r->y);
  return nullptr;
}
// Runs one batch-1 rc_predict on a thread whose 1 MiB stack is painted with kPaint; returns the
// bytes overwritten (the stack grows down on every target we build for, so the lowest
// overwritten byte bounds it; thread start-up frames included), or 0 if the call failed.
size_t peak_stack_of_predict(Aligned& blob, const float* x, float* y) {
  Aligned arena(rc_arena_bytes(blob.data(), blob.bytes, 1));
  constexpr size_t kStack = 1 << 20;
  std::vector<unsigned char> stack(kStack + 4096);
  unsigned char* base = stack.data() + (4096 - reinterpret_cast<uintptr_t>(stack.data()) % 4096) % 4096;
  std::memset(base, kPaint, kStack);
  StackRun run{blob.data(), blob.bytes, arena.data(), arena.bytes, x, y, -1};
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) != 0) return 0;
  pthread_t t;
  const bool ok = pthread_attr_setstack(&attr, base, kStack) == 0 && pthread_create(&t, &attr, run_predict, &run) == 0 &&
                  pthread_join(t, nullptr) == 0;
  pthread_attr_destroy(&attr);
  if (!ok || run.rc != RC_OK) return 0;
  size_t lowest = 0;
  while (lowest < kStack && base[lowest] == kPaint) ++lowest;
  return kStack - lowest;
}
#endif

TEST(InferFootprint, PeakStackOfPredictIsSmall) {
#if !defined(RC_PAINT_STACK)
  GTEST_SKIP() << "stack painting needs a plain POSIX build";
#else
  Case c;
  std::vector<float> y(size_t(c.x.numel()));
  const size_t used = peak_stack_of_predict(c.blob, c.x.data(), y.data());
  std::printf("[footprint] peak stack of rc_predict (21 joints, golden bundle, thread start included): %zu bytes\n", used);
  EXPECT_LT(used, size_t(16 * 1024)) << "rc_predict should fit a small embedded stack";
  EXPECT_GT(used, size_t(0)) << "rc_predict failed";
#endif
}

// Blob, arena and stack bytes of the paper configurations (weights from the default
// initialisation: the sizes do not depend on the values).
TEST(InferFootprint, PaperConfigurations) {
  for (int joints : {21, 24})
  for (const deploy::BatchNormStorage bn : {deploy::BatchNormStorage::keep, deploy::BatchNormStorage::fold}) {
    model::Config cfg;  // the paper H3.6M configuration; CMU differs in the joint count
    cfg.num_joints = joints;
    model::ResChunk m(cfg, 1);
    core::Bundle state;
    m.save_state(state);
    const std::vector<unsigned char> blob = deploy::make_blob(cfg, state, bn);
    const bool folded = bn == deploy::BatchNormStorage::fold;
    // The shipped models (docs/models/*.rcb) must be at most 20 MB each; folded blobs are what ships.
    if (folded) {
      EXPECT_LE(blob.size(), size_t(20'000'000)) << "folded blob over the 20 MB shipping limit";
    }
    Aligned a(blob);
    rc_info info;
    ASSERT_EQ(rc_blob_info(a.data(), a.bytes, &info), RC_OK);
    EXPECT_EQ(info.nodes, 3 * joints);
    const size_t arena1 = rc_arena_bytes(a.data(), a.bytes, 1), arena128 = rc_arena_bytes(a.data(), a.bytes, 128);
    const char* name = joints == 21 ? (folded ? "paper H3.6M, BatchNorm folded" : "paper H3.6M, BatchNorm kept")
                                    : (folded ? "paper CMU, BatchNorm folded" : "paper CMU, BatchNorm kept");
    std::printf("[footprint] %s: blob %zu bytes, arena batch 1 %zu bytes, batch 128 %zu bytes\n", name, blob.size(),
                arena1, arena128);
    EXPECT_GT(arena1, 0u);
    EXPECT_GT(arena128, arena1);  // the GEMM packing scratch is the same for every batch
#if defined(RC_PAINT_STACK)
    std::vector<float> x(size_t(info.nodes) * size_t(info.t_in)), y(size_t(info.nodes) * size_t(info.t_out));
    for (size_t i = 0; i < x.size(); ++i) x[i] = 0.01f * float(i % 97) - 0.4f;
    const size_t used = peak_stack_of_predict(a, x.data(), y.data());
    std::printf("[footprint] %s: peak stack of rc_predict, batch 1 (thread start included): %zu bytes\n", name, used);
    EXPECT_LT(used, size_t(16 * 1024)) << "rc_predict should fit a small embedded stack";
    EXPECT_GT(used, size_t(0)) << "rc_predict failed";
#endif
  }
}

}  // namespace
}  // namespace rc::infer
