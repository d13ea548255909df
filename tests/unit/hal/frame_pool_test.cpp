// FramePool: the cameras' buffers between a producer and a consumer (sim and replay cameras).
#include "hal/frame_pool.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ssl::hal {
namespace {

TEST(FramePool, FramesComeOutInOrderWithTheirStampsAndBuffers) {
  ManualClock clock;
  FramePool pool(8, 4, clock, {}, 1'000'000);
  for (std::uint32_t seq = 10; seq < 13; ++seq) {
    const int i = pool.take();
    ASSERT_GE(i, 0);
    pool.buffer(i).row(0)[0] = static_cast<std::uint8_t>(seq);
    pool.queue(i, seq, 1000 * seq);
  }
  for (std::uint32_t seq = 10; seq < 13; ++seq) {
    CameraFrame f;
    ASSERT_EQ(pool.acquire(0, f), IoResult::kOk);
    EXPECT_EQ(f.sequence, seq);
    EXPECT_EQ(f.t_capture_ns, 1000 * seq);
    EXPECT_EQ(f.image.width, 8);
    EXPECT_EQ(f.image.row(0)[0], seq);
    EXPECT_TRUE(pool.release(f));
  }
  CameraFrame none;
  EXPECT_EQ(pool.acquire(0, none), IoResult::kWouldBlock) << "nothing queued, no sleep function";
  EXPECT_EQ(pool.framesOk(), 3U);
}

TEST(FramePool, AConsumerHoldingEveryBufferDropsTheProducersFrameNeverBlocksIt) {
  ManualClock clock;
  FramePool pool(4, 4, clock, {}, 1'000'000);
  std::vector<CameraFrame> held(FramePool::kBuffers);
  for (int n = 0; n < FramePool::kBuffers; ++n) {
    const int i = pool.take();
    ASSERT_GE(i, 0);
    pool.queue(i, static_cast<std::uint32_t>(n), 0);
    ASSERT_EQ(pool.acquire(0, held[static_cast<std::size_t>(n)]), IoResult::kOk);
  }
  EXPECT_EQ(pool.take(), -1);
  EXPECT_EQ(pool.droppedNoBuffer(), 1U);
  EXPECT_TRUE(pool.release(held[2]));
  EXPECT_EQ(pool.take(), held[2].buffer_index) << "the released buffer is the free one";
}

TEST(FramePool, ASecondReleaseOrAForeignTokenIsRefusedAndCounted) {
  ManualClock clock;
  FramePool pool(4, 4, clock, {}, 1'000'000);
  const int i = pool.take();
  pool.queue(i, 1, 0);
  CameraFrame f;
  ASSERT_EQ(pool.acquire(0, f), IoResult::kOk);
  EXPECT_TRUE(pool.release(f));
  EXPECT_FALSE(pool.release(f));
  CameraFrame foreign = f;
  foreign.buffer_index = FramePool::kBuffers;
  EXPECT_FALSE(pool.release(foreign));
  EXPECT_EQ(pool.badReleases(), 2U);
  // The buffer went back to the free list once: all kBuffers can be taken, and no more.
  for (int n = 0; n < FramePool::kBuffers; ++n) EXPECT_GE(pool.take(), 0);
  EXPECT_EQ(pool.take(), -1);
}

TEST(FramePool, WithASleepFunctionAcquirePollsUntilTheTimeout) {
  ManualClock clock;
  int sleeps = 0;
  FramePool pool(
      4, 4, clock,
      [&](std::int64_t ns) {
        ++sleeps;
        EXPECT_LE(ns, 1'000'000);
        clock.advance(ns);
      },
      1'000'000);
  CameraFrame f;
  EXPECT_EQ(pool.acquire(5'500'000, f), IoResult::kWouldBlock);
  EXPECT_EQ(sleeps, 6) << "five whole polls and the half left";
}

}  // namespace
}  // namespace ssl::hal
