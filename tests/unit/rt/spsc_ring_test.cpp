// SpscRing: FIFO order, capacity, drop counting, in-place push/peek, layout (single thread).
#include "rt/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <memory>

#include "rt/cache_line.hpp"

namespace ssl::rt {
namespace {

TEST(SpscRing, StartsEmpty) {
  SpscRing<int, 4> ring;
  int v = -1;
  EXPECT_FALSE(ring.tryPop(&v));
  EXPECT_EQ(v, -1);
  EXPECT_EQ(ring.front(), nullptr);
  EXPECT_EQ(ring.sizeApprox(), 0U);
  EXPECT_EQ(ring.freeSlots(), 4U);
  EXPECT_EQ(ring.dropped(), 0U);
}

TEST(SpscRing, KeepsFifoOrderAcrossManyWraps) {
  SpscRing<int, 8> ring;
  int next_in = 0;
  int next_out = 0;
  // Push 3, pop 2 repeatedly, then drain: indices wrap the 8 slots many times.
  for (int round = 0; round < 200; ++round) {
    for (int i = 0; i < 3 && ring.freeSlots() > 0; ++i) ASSERT_TRUE(ring.tryPush(next_in++));
    for (int i = 0; i < 2; ++i) {
      int v = -1;
      ASSERT_TRUE(ring.tryPop(&v));
      ASSERT_EQ(v, next_out++);
    }
  }
  int v = -1;
  while (ring.tryPop(&v)) ASSERT_EQ(v, next_out++);
  EXPECT_EQ(next_out, next_in);
  EXPECT_EQ(ring.dropped(), 0U);
}

TEST(SpscRing, UsesAllNSlotsThenDropsAndCounts) {
  SpscRing<int, 4> ring;
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.tryPush(i));
  EXPECT_EQ(ring.freeSlots(), 0U);
  EXPECT_EQ(ring.sizeApprox(), 4U);
  EXPECT_FALSE(ring.tryPush(100));
  EXPECT_FALSE(ring.tryPush(101));
  EXPECT_EQ(ring.dropped(), 2U);
  // The dropped messages are the new ones: the ring still holds 0..3.
  for (int i = 0; i < 4; ++i) {
    int v = -1;
    ASSERT_TRUE(ring.tryPop(&v));
    EXPECT_EQ(v, i);
  }
  EXPECT_TRUE(ring.tryPush(5));
  EXPECT_EQ(ring.dropped(), 2U);
}

TEST(SpscRing, PushWithFillsInPlaceAndIsNotCalledWhenFull) {
  struct Big {
    std::uint64_t words[16];
  };
  SpscRing<Big, 2> ring;
  int calls = 0;
  auto fill = [&calls](Big& b) {
    ++calls;
    for (std::uint64_t i = 0; i < 16; ++i) b.words[i] = i * 3;
  };
  EXPECT_TRUE(ring.tryPushWith(fill));
  EXPECT_TRUE(ring.tryPushWith(fill));
  EXPECT_FALSE(ring.tryPushWith(fill));
  EXPECT_EQ(calls, 2);
  EXPECT_EQ(ring.dropped(), 1U);
  Big* b = ring.front();
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->words[15], 45U);
  ring.popFront();
  EXPECT_EQ(ring.sizeApprox(), 1U);
}

TEST(SpscRing, FrontPeeksWithoutConsuming) {
  SpscRing<int, 4> ring;
  ASSERT_TRUE(ring.tryPush(7));
  ASSERT_TRUE(ring.tryPush(8));
  // Each pointer is checked before it is read: at -O3, g++'s -Wnull-dereference sees the
  // null path of an unchecked front() (the release preset builds with -Werror).
  const int* first = ring.front();
  ASSERT_NE(first, nullptr);
  EXPECT_EQ(*first, 7);
  EXPECT_EQ(ring.front(), first);  // peeking again: the same slot, not consumed
  ring.popFront();
  const int* second = ring.front();
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(*second, 8);
}

TEST(SpscRing, MovesMoveOnlyValues) {
  SpscRing<std::unique_ptr<int>, 2> ring;
  ASSERT_TRUE(ring.tryPush(std::make_unique<int>(42)));
  std::unique_ptr<int> out;
  ASSERT_TRUE(ring.tryPop(&out));
  ASSERT_NE(out, nullptr);
  EXPECT_EQ(*out, 42);
}

// The producer's and the consumer's indices are on different cache lines, and neither shares
// a line with the slots: otherwise each push would invalidate the consumer's line.
TEST(SpscRing, IndicesAndSlotsOnSeparateCacheLines) {
  using Ring = SpscRing<std::uint32_t, 16>;
  EXPECT_EQ(alignof(Ring), kCacheLineBytes);
  // 2 index lines + the slots (64 bytes) = 3 lines: no two parts share one.
  EXPECT_EQ(sizeof(Ring), 3 * kCacheLineBytes);
}

}  // namespace
}  // namespace ssl::rt
