// The recycled free lists (core/recycler.hpp): inside a scope a freed block comes back for the
// next request of its size; outside one nothing is listed; small sizes share a power-of-two
// block; LongLivedAllocations bypass the lists; the outermost scope empties them.
#include "core/recycler.hpp"

#include <gtest/gtest.h>

namespace rc::core {
namespace {

TEST(Recycler, ReusesAFreedBlockOfTheSameSizeInsideAScope) {
  RecyclingScope scope;
  void* a = recycled_allocate(100000);
  recycled_deallocate(a, 100000);
  EXPECT_EQ(recycled_bytes_listed(), 100000u);
  void* b = recycled_allocate(100000);
  EXPECT_EQ(a, b);
  EXPECT_EQ(recycled_bytes_listed(), 0u);
  void* c = recycled_allocate(100004);  // large sizes are exact: another block
  EXPECT_NE(b, c);
  recycled_deallocate(b, 100000);
  recycled_deallocate(c, 100004);
}

TEST(Recycler, SmallSizesShareAPowerOfTwoBlock) {
  RecyclingScope scope;
  void* a = recycled_allocate(70);  // a 128-byte block
  recycled_deallocate(a, 70);
  void* b = recycled_allocate(120);
  EXPECT_EQ(a, b);
  recycled_deallocate(b, 120);
}

TEST(Recycler, NothingIsListedOutsideAScopeAndTheScopeEmptiesTheLists) {
  void* a = recycled_allocate(5000);
  recycled_deallocate(a, 5000);
  EXPECT_EQ(recycled_bytes_listed(), 0u);
  {
    RecyclingScope outer;
    {
      RecyclingScope inner;
      recycled_deallocate(recycled_allocate(5000), 5000);
    }
    EXPECT_EQ(recycled_bytes_listed(), 5000u);  // the inner scope is not the outermost
  }
  EXPECT_EQ(recycled_bytes_listed(), 0u);
}

TEST(Recycler, LongLivedAllocationsBypassTheLists) {
  RecyclingScope scope;
  void* a = recycled_allocate(9000);
  recycled_deallocate(a, 9000);
  {
    LongLivedAllocations long_lived;
    void* b = recycled_allocate(9000);
    EXPECT_NE(a, b);
    EXPECT_EQ(recycled_bytes_listed(), 9000u);  // a stays listed for the next step
    recycled_deallocate(b, 9000);
  }
  EXPECT_EQ(recycled_bytes_listed(), 18000u);
}

TEST(Recycler, ContainersUseTheLists) {
  RecyclingScope scope;
  const float* first = nullptr;
  {
    RecycledVector<float> v(4096, 1.0f);
    first = v.data();
  }
  RecycledVector<float> w(4096, 2.0f);
  EXPECT_EQ(w.data(), first);
  EXPECT_EQ(w[4095], 2.0f);
}

}  // namespace
}  // namespace rc::core
