// TripleBuffer: newest value wins, generations, skipped counts, no new data (single thread).
#include "rt/triple_buffer.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ssl::rt {
namespace {

TEST(TripleBuffer, NothingBeforeTheFirstPublish) {
  TripleBuffer<int> tb;
  const auto u = tb.update();
  EXPECT_FALSE(u.is_new);
  EXPECT_EQ(u.generation, 0U);
  EXPECT_EQ(u.skipped, 0U);
  EXPECT_EQ(tb.read(), 0);
  EXPECT_EQ(tb.generation(), 0U);
}

TEST(TripleBuffer, ReaderGetsTheNewestValueAndItsGeneration) {
  TripleBuffer<int> tb;
  EXPECT_EQ(tb.write(10), 1U);
  auto u = tb.update();
  EXPECT_TRUE(u.is_new);
  EXPECT_EQ(u.generation, 1U);
  EXPECT_EQ(u.skipped, 0U);
  EXPECT_EQ(tb.read(), 10);
  // No publish since: not new, same value.
  u = tb.update();
  EXPECT_FALSE(u.is_new);
  EXPECT_EQ(u.generation, 1U);
  EXPECT_EQ(tb.read(), 10);
}

TEST(TripleBuffer, CountsSkippedGenerations) {
  TripleBuffer<int> tb;
  for (int i = 1; i <= 5; ++i) tb.write(i * 100);
  auto u = tb.update();
  EXPECT_TRUE(u.is_new);
  EXPECT_EQ(u.generation, 5U);
  EXPECT_EQ(u.skipped, 4U);  // 1..4 were overwritten unseen
  EXPECT_EQ(tb.read(), 500);
  tb.write(600);
  u = tb.update();
  EXPECT_EQ(u.skipped, 0U);
  EXPECT_EQ(tb.read(), 600);
  tb.write(700);
  tb.write(800);
  u = tb.update();
  EXPECT_EQ(u.generation, 8U);
  EXPECT_EQ(u.skipped, 1U);
  EXPECT_EQ(tb.read(), 800);
  EXPECT_EQ(tb.published(), 8U);
}

TEST(TripleBuffer, WriteBufferThenPublishAndReadStaysPutUntilUpdate) {
  TripleBuffer<std::string> tb;
  tb.writeBuffer() = "first";
  tb.publish();
  tb.update();
  EXPECT_EQ(tb.read(), "first");
  // A publish does not change what the reader holds until it calls update().
  tb.writeBuffer() = "second";
  tb.publish();
  EXPECT_EQ(tb.read(), "first");
  tb.writeBuffer() = "third";
  tb.publish();
  EXPECT_EQ(tb.read(), "first");
  const auto u = tb.update();
  EXPECT_EQ(tb.read(), "third");
  EXPECT_EQ(u.skipped, 1U);
}

// The producer never gets the reader's slot back: after many publishes without an update,
// read() still holds the value taken.
TEST(TripleBuffer, ProducerNeverWritesTheReadersSlot) {
  TripleBuffer<int> tb;
  tb.write(1);
  tb.update();
  const int* held = &tb.read();
  for (int i = 2; i < 50; ++i) {
    tb.write(i);
    EXPECT_EQ(*held, 1);
  }
  tb.update();
  EXPECT_EQ(tb.read(), 49);
}

}  // namespace
}  // namespace ssl::rt
