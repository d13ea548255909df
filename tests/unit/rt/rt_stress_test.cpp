// Two-thread stress tests of SpscRing and TripleBuffer (label tsan: also run under
// ThreadSanitizer). They check what the types promise, not timing: every message arrives in
// order exactly once or is counted as dropped; latest values never tear.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "rt/spsc_ring.hpp"
#include "rt/triple_buffer.hpp"

namespace ssl::rt {
namespace {

// Sizes that keep each test well under 10 s under ThreadSanitizer on 2 shared cores.
constexpr std::uint64_t kMessages = 200'000;
constexpr std::uint64_t kGenerations = 100'000;
// Every this many messages the producer waits until the consumer has caught up with what was
// published, so the two threads really interleave (a producer that finished before the
// consumer started would prove nothing) whatever the scheduler does; in between they race.
constexpr std::uint64_t kCheckpoint = 1000;

void waitFor(const std::atomic<std::uint64_t>& value, std::uint64_t at_least) {
  while (value.load(std::memory_order_acquire) < at_least) std::this_thread::yield();
}

// A message whose fields all derive from its sequence number, so a torn or stale slot shows.
struct Message {
  std::uint64_t seq = 0;
  std::uint64_t drops_before = 0;  // the producer's drop count when it pushed this message
  std::uint64_t check[4] = {};
};

Message makeMessage(std::uint64_t seq, std::uint64_t drops_before) {
  Message m;
  m.seq = seq;
  m.drops_before = drops_before;
  for (std::uint64_t i = 0; i < 4; ++i) m.check[i] = seq * 2654435761U + i;
  return m;
}

bool intact(const Message& m) {
  for (std::uint64_t i = 0; i < 4; ++i) {
    if (m.check[i] != m.seq * 2654435761U + i) return false;
  }
  return true;
}

// The producer never waits: when the ring is full, messages are dropped. The consumer must
// get the rest in order, each once, with the gaps exactly the drops counted in between.
TEST(RtStress, SpscRingEveryMessageInOrderOnceOrCountedAsDropped) {
  SpscRing<Message, 64> ring;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> consumed{0};  // 1 + seq of the last message received
  std::thread producer([&] {
    std::uint64_t pushed = 0;  // 1 + seq of the last message pushed
    for (std::uint64_t seq = 0; seq < kMessages; ++seq) {
      if (seq % kCheckpoint == 0) waitFor(consumed, pushed);
      if (ring.tryPush(makeMessage(seq, ring.dropped()))) pushed = seq + 1;
    }
    done.store(true, std::memory_order_release);
  });

  std::uint64_t received = 0;
  std::uint64_t expected_seq = 0;
  std::uint64_t last_drops = 0;
  std::uint64_t bad = 0;
  Message m;
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    while (ring.tryPop(&m)) {
      // The gap since the previous message equals the drops the producer counted in between.
      if (m.seq != expected_seq + (m.drops_before - last_drops) || !intact(m)) ++bad;
      // Consumer-side guarantee: dropped() includes every drop before a popped message.
      if (ring.dropped() < m.drops_before) ++bad;
      expected_seq = m.seq + 1;
      last_drops = m.drops_before;
      ++received;
      consumed.store(m.seq + 1, std::memory_order_release);
    }
    if (finished) break;
  }
  producer.join();
  EXPECT_EQ(bad, 0U);
  EXPECT_EQ(received + ring.dropped(), kMessages);
  EXPECT_GE(received, kMessages / kCheckpoint);  // at least one per checkpoint
  std::printf("[rt-stress] ring 64 slots: %llu received, %llu dropped\n",
              static_cast<unsigned long long>(received),
              static_cast<unsigned long long>(ring.dropped()));
}

// With the producer pushing only into the slots freeSlots() promised, and the consumer
// popping the count sizeApprox() promised, every call succeeds and nothing is lost.
TEST(RtStress, SpscRingLosslessWhenTheProducerRespectsFreeSlots) {
  SpscRing<Message, 16> ring;
  std::atomic<std::uint64_t> failed_pushes{0};
  std::thread producer([&] {
    std::uint64_t seq = 0;
    while (seq < kMessages) {
      std::size_t free_slots = ring.freeSlots();
      if (free_slots == 0) {
        std::this_thread::yield();
        continue;
      }
      for (; free_slots > 0 && seq < kMessages; --free_slots, ++seq) {
        if (!ring.tryPush(makeMessage(seq, 0))) failed_pushes.fetch_add(1);
      }
    }
  });
  std::uint64_t next = 0;
  std::uint64_t bad = 0;
  std::uint64_t failed_pops = 0;
  Message m;
  while (next < kMessages) {
    std::size_t n = ring.sizeApprox();
    if (n == 0) {
      std::this_thread::yield();
      continue;
    }
    for (; n > 0; --n) {
      if (!ring.tryPop(&m)) {
        ++failed_pops;
        break;
      }
      if (m.seq != next || !intact(m)) ++bad;
      next = m.seq + 1;
    }
  }
  producer.join();
  EXPECT_EQ(bad, 0U);
  EXPECT_EQ(failed_pushes.load(), 0U);
  EXPECT_EQ(failed_pops, 0U);
  EXPECT_EQ(ring.dropped(), 0U);
  EXPECT_EQ(next, kMessages);
}

// A value that is wrong if any field comes from another write. Generation 0 is all zeros,
// like a default-constructed one.
struct Estimate {
  std::uint64_t generation = 0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  std::uint64_t words[9] = {};
};

Estimate makeEstimate(std::uint64_t g) {
  Estimate e;
  e.generation = g;
  e.x = static_cast<double>(g) * 0.5;
  e.y = -static_cast<double>(g);
  e.z = static_cast<double>(g) * 1.25;
  for (std::uint64_t i = 0; i < 9; ++i) e.words[i] = g * (i + 1) * 0x9E3779B97F4A7C15ULL;
  return e;
}

bool consistent(const Estimate& e) {
  const auto g = static_cast<double>(e.generation);
  if (e.x != g * 0.5 || e.y != -g || e.z != g * 1.25) return false;
  for (std::uint64_t i = 0; i < 9; ++i) {
    if (e.words[i] != e.generation * (i + 1) * 0x9E3779B97F4A7C15ULL) return false;
  }
  return true;
}

TEST(RtStress, TripleBufferNeverTearsAndCountsEveryGeneration) {
  TripleBuffer<Estimate> tb;
  std::atomic<bool> done{false};
  std::atomic<std::uint64_t> seen{0};  // generation of the consumer's last value
  std::thread producer([&] {
    for (std::uint64_t g = 1; g <= kGenerations; ++g) {
      if (g % kCheckpoint == 0) waitFor(seen, g - 1);
      // The generation the buffer assigns is the one written in the value.
      tb.writeBuffer() = makeEstimate(g);
      if (tb.publish() != g) std::abort();
    }
    done.store(true, std::memory_order_release);
  });
  std::uint64_t last = 0;
  std::uint64_t taken = 0;
  std::uint64_t skipped = 0;
  std::uint64_t bad = 0;
  for (;;) {
    const bool finished = done.load(std::memory_order_acquire);
    const auto u = tb.update();
    if (u.is_new) {
      const Estimate& e = tb.read();
      if (!consistent(e) || e.generation != u.generation) ++bad;
      if (u.generation <= last || u.skipped != u.generation - last - 1) ++bad;
      skipped += u.skipped;
      last = u.generation;
      ++taken;
      seen.store(last, std::memory_order_release);
    } else if (u.generation != last) {
      ++bad;
    }
    if (finished && !u.is_new) {
      // Everything was published before `done`: one more update() must find nothing new.
      break;
    }
  }
  producer.join();
  EXPECT_EQ(bad, 0U);
  EXPECT_EQ(last, kGenerations);  // the final value always reaches the reader
  EXPECT_EQ(taken + skipped, kGenerations);
  EXPECT_GE(taken, kGenerations / kCheckpoint);
  std::printf("[rt-stress] triple buffer: %llu taken, %llu skipped\n",
              static_cast<unsigned long long>(taken), static_cast<unsigned long long>(skipped));
}

}  // namespace
}  // namespace ssl::rt
