// TransferReceiver: reassembly of good transfers, and every kind of bad frame rejected and
// counted in its own counter.
#include "hal/dronecan/transfer_receiver.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/msg/static_temperature.hpp"
#include "hal/dronecan/transfer_encoder.hpp"

namespace ssl::hal::dronecan {
namespace {

using Bytes = std::vector<std::uint8_t>;
constexpr std::int64_t kMs = 1'000'000;
const DataType kRaw = msg::RawCommand::kType;
const DataType kTemp = msg::StaticTemperature::kType;

// Frames of a RawCommand transfer from `node` with the given payload and transfer id.
std::vector<CanFrame> framesOf(const Bytes& payload, std::uint8_t tid, std::uint8_t node = 10,
                               std::int64_t t_ns = 0, const DataType& type = kRaw) {
  std::array<CanFrame, 8> buf{};
  const std::size_t n = encodeTransfer({8, type.id, type.signature, node, tid}, payload, buf, t_ns);
  return {buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n)};
}

Bytes fourteenBytes() {
  Bytes b(14);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = static_cast<std::uint8_t>(0x10 + i);
  return b;
}

class ReceiverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(rx_.accept(kRaw));
    ASSERT_TRUE(rx_.accept(kTemp));
  }
  // Pushes frames; returns the number of transfers completed, keeping the last payload.
  int push(const std::vector<CanFrame>& frames) {
    int done = 0;
    for (const CanFrame& f : frames) {
      RxTransfer t;
      if (rx_.push(f, t)) {
        ++done;
        last_ = t;
        last_payload_.assign(t.payload.begin(), t.payload.end());
      }
    }
    return done;
  }
  // Every pushed frame lands in exactly one counter.
  void expectAccounted() const {
    const RxCounters& c = rx_.counters();
    EXPECT_EQ(c.frames, c.transfers + c.in_progress_frames + c.ignored_foreign + c.ignored_type +
                            c.ignored_service + c.rejectedFrames());
  }

  TransferReceiver rx_;
  RxTransfer last_;
  Bytes last_payload_;
};

TEST_F(ReceiverTest, SingleFrameTransfer) {
  EXPECT_EQ(push(framesOf({1, 2, 3}, 5, 10, 123)), 1);
  EXPECT_EQ(last_payload_, (Bytes{1, 2, 3}));
  EXPECT_EQ(last_.source_node_id, 10);
  EXPECT_EQ(last_.transfer_id, 5);
  EXPECT_EQ(last_.data_type_id, kRaw.id);
  EXPECT_EQ(last_.priority, 8);
  EXPECT_EQ(last_.t_ns, 123);
  expectAccounted();
}

TEST_F(ReceiverTest, MultiFrameTransferIsStampedWithItsFirstFrame) {
  std::vector<CanFrame> frames = framesOf(fourteenBytes(), 0);
  ASSERT_EQ(frames.size(), 3u);
  for (std::size_t i = 0; i < frames.size(); ++i)
    frames[i].timestamp_ns = 1000 + static_cast<std::int64_t>(i);
  EXPECT_EQ(push(frames), 1);
  EXPECT_EQ(last_payload_, fourteenBytes());
  EXPECT_EQ(last_.t_ns, 1000);
  EXPECT_EQ(rx_.counters().in_progress_frames, 2u);
  expectAccounted();
}

TEST_F(ReceiverTest, ConsecutiveTransfersAndTransferIdWrap) {
  for (int k = 0; k < 40; ++k) {
    ASSERT_EQ(push(framesOf(fourteenBytes(), static_cast<std::uint8_t>(k % 32))), 1) << k;
  }
  EXPECT_EQ(rx_.counters().transfers, 40u);
  EXPECT_EQ(rx_.counters().rejectedFrames(), 0u);
}

TEST_F(ReceiverTest, SessionsAreSeparatePerSourceNode) {
  // Interleaved frames of two nodes reassemble independently.
  const auto a = framesOf(fourteenBytes(), 0, 10);
  const auto b = framesOf(Bytes(14, 0xAB), 0, 11);
  EXPECT_EQ(push({a[0], b[0], a[1], b[1], a[2]}), 1);
  EXPECT_EQ(last_.source_node_id, 10);
  EXPECT_EQ(push({b[2]}), 1);
  EXPECT_EQ(last_.source_node_id, 11);
  EXPECT_EQ(last_payload_, Bytes(14, 0xAB));
}

TEST_F(ReceiverTest, WrongCrcIsRejected) {
  auto frames = framesOf(fourteenBytes(), 0);
  frames[1].data[3] ^= 0x01;  // one payload bit
  EXPECT_EQ(push(frames), 0);
  EXPECT_EQ(rx_.counters().bad_crc, 1u);
  // A wrong signature (another data type's CRC seed) fails the same way.
  auto other = framesOf(fourteenBytes(), 1, 10, 0, {kRaw.id, kTemp.signature, 35, ""});
  EXPECT_EQ(push(other), 0);
  EXPECT_EQ(rx_.counters().bad_crc, 2u);
  // The receiver recovers with the next good transfer.
  EXPECT_EQ(push(framesOf(fourteenBytes(), 2)), 1);
  expectAccounted();
}

TEST_F(ReceiverTest, BadToggleIsRejected) {
  auto frames = framesOf(fourteenBytes(), 0);
  frames[1].data[7] ^= 0x20;  // toggle of the second frame: 0 instead of 1
  EXPECT_EQ(push(frames), 0);
  // The second frame is out of sequence; so is the third (toggle 0 while 1 is expected).
  EXPECT_EQ(rx_.counters().bad_toggle, 2u);
  // A duplicated middle frame (a CAN retransmission seen twice) is caught by the toggle.
  auto dup = framesOf(fourteenBytes(), 1);
  EXPECT_EQ(push({dup[0], dup[1], dup[1], dup[2]}), 1);
  EXPECT_EQ(rx_.counters().bad_toggle, 3u);
  EXPECT_EQ(rx_.counters().missing_end, 1u);  // the first transfer never ended
  // A single-frame transfer must have toggle 0.
  auto single = framesOf({1, 2}, 7);
  single[0].data[2] |= 0x20;
  EXPECT_EQ(push(single), 0);
  expectAccounted();
}

TEST_F(ReceiverTest, MissingEndIsRejectedWhenTheNextTransferStarts) {
  auto first = framesOf(fourteenBytes(), 0);
  EXPECT_EQ(push({first[0], first[1]}), 0);  // the end frame is lost
  EXPECT_EQ(push(framesOf(fourteenBytes(), 1)), 1);
  EXPECT_EQ(rx_.counters().missing_end, 1u);
  expectAccounted();
}

TEST_F(ReceiverTest, MissingStartIsRejected) {
  auto frames = framesOf(fourteenBytes(), 0);
  EXPECT_EQ(push({frames[1], frames[2]}), 0);
  EXPECT_GE(rx_.counters().missed_start, 1u);
  EXPECT_EQ(rx_.counters().transfers, 0u);
  expectAccounted();
}

TEST_F(ReceiverTest, WrongTransferIdIsRejected) {
  auto frames = framesOf(fourteenBytes(), 4);
  frames[1].data[7] = static_cast<std::uint8_t>((frames[1].data[7] & 0xE0u) | 9u);  // tid 9
  EXPECT_EQ(push(frames), 0);
  EXPECT_EQ(rx_.counters().bad_transfer_id, 1u);
  expectAccounted();
}

TEST_F(ReceiverTest, DuplicatedSingleFrameIsStale) {
  const auto f = framesOf({1, 2, 3}, 6);
  EXPECT_EQ(push({f[0], f[0], f[0]}), 1);
  EXPECT_EQ(rx_.counters().stale, 2u);
  expectAccounted();
}

TEST_F(ReceiverTest, UnexpectedLengthsAreRejected) {
  // A middle frame that is not full.
  auto frames = framesOf(fourteenBytes(), 0);
  frames[1].dlc = 5;
  frames[1].data[4] = frames[1].data[7];  // keep a plausible tail byte
  EXPECT_EQ(push(frames), 0);
  EXPECT_EQ(rx_.counters().bad_length, 1u);
  // An empty frame has no tail byte.
  CanFrame empty = CanFrame::extended(frames[0].id, {});
  EXPECT_EQ(push({empty}), 0);
  EXPECT_EQ(rx_.counters().bad_length, 2u);
  // StaticTemperature is 4 bytes: a 6-byte payload is longer than the type allows.
  EXPECT_EQ(push(framesOf({1, 2, 3, 4, 5, 6}, 0, 20, 0, kTemp)), 0);
  EXPECT_EQ(rx_.counters().too_long, 1u);
  // RawCommand is at most 35 bytes: a 40-byte multi-frame transfer is cut off.
  EXPECT_EQ(push(framesOf(Bytes(40, 0), 3)), 0);
  EXPECT_EQ(rx_.counters().too_long, 2u);
  expectAccounted();
}

TEST_F(ReceiverTest, TransferIdTimeoutDropsAStalledTransfer) {
  auto frames = framesOf(fourteenBytes(), 0);
  frames[0].timestamp_ns = 0;
  frames[1].timestamp_ns = 2500 * kMs;  // more than 2 s later
  frames[2].timestamp_ns = 2501 * kMs;
  EXPECT_EQ(push(frames), 0);
  EXPECT_EQ(rx_.counters().timed_out, 1u);
  // After a long silence any transfer id is accepted again (spec: tid timeout).
  EXPECT_EQ(push(framesOf({1}, 0, 10, 6000 * kMs)), 1);
  EXPECT_EQ(push(framesOf({1}, 0, 10, 9000 * kMs)), 1);
  expectAccounted();
}

TEST_F(ReceiverTest, ForeignUnknownServiceAndAnonymousFrames) {
  EXPECT_EQ(push({CanFrame::standard(0x123, {1, 2, 0xC0})}), 0);
  EXPECT_EQ(rx_.counters().ignored_foreign, 1u);
  EXPECT_EQ(push(framesOf({1}, 0, 10, 0, {1063, 0, 7, ""})), 0);  // not accepted
  EXPECT_EQ(rx_.counters().ignored_type, 1u);
  EXPECT_EQ(push({CanFrame::extended(serviceCanId(4, 1, true, 42, 10), {0xC0})}), 0);
  EXPECT_EQ(rx_.counters().ignored_service, 1u);
  // An anonymous multi-frame transfer is forbidden (type 1 accepted for the test).
  ASSERT_TRUE(rx_.accept({1, 0x1234, 16, "test.Anon"}));
  CanFrame anon = CanFrame::extended(anonymousCanId(30, 7, 1), {1, 2, 3, 4, 5, 6, 7, 0x80});
  EXPECT_EQ(push({anon}), 0);
  EXPECT_EQ(rx_.counters().anonymous_multiframe, 1u);
  anon.data[7] = 0xC0;  // single frame: accepted, source node 0
  EXPECT_EQ(push({anon}), 1);
  EXPECT_EQ(last_.kind, TransferKind::kAnonymous);
  EXPECT_EQ(last_.source_node_id, 0);
  expectAccounted();
}

TEST_F(ReceiverTest, SessionTableFullIsCountedAndStaleSessionsAreReused) {
  for (int node = 1; node <= static_cast<int>(TransferReceiver::kMaxSessions); ++node) {
    ASSERT_EQ(push(framesOf({1}, 0, static_cast<std::uint8_t>(node), 0)), 1);
  }
  EXPECT_EQ(push(framesOf({1}, 0, 100, 1 * kMs)), 0);
  EXPECT_EQ(rx_.counters().no_session, 1u);
  // Three seconds later the old sessions are past the transfer-id timeout: reused.
  EXPECT_EQ(push(framesOf({1}, 0, 100, 3000 * kMs)), 1);
  expectAccounted();
}

TEST_F(ReceiverTest, RandomCorruptionNeverDeliversAWrongPayload) {
  // Multi-frame transfers of a known pattern; random bit flips, drops and duplicates in the
  // frames. Whatever gets through must be intact (the transfer CRC's job; single-frame
  // transfers have no CRC: on a real bus the controller's CRC drops corrupted frames), and
  // every frame is accounted for.
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> pct(0, 99);
  int delivered = 0;
  for (int k = 0; k < 3000; ++k) {
    Bytes payload(8 + static_cast<std::size_t>(k % 28));  // 8..35 bytes: 2..6 frames
    for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(k + i);
    for (CanFrame f : framesOf(payload, static_cast<std::uint8_t>(k % 32), 10, k * kMs)) {
      const int r = pct(rng);
      if (r < 3) continue;  // dropped
      if (r < 6) {
        // Payload bytes only: a flipped tail bit can turn a frame into a valid single-frame
        // transfer, which no DroneCAN receiver can detect (it relies on the CAN CRC).
        f.data[static_cast<std::size_t>(pct(rng) % (f.dlc - 1))] ^=
            static_cast<std::uint8_t>(1u << (pct(rng) % 8));  // corrupted
      }
      const int copies = r >= 6 && r < 9 ? 2 : 1;  // duplicated
      for (int c = 0; c < copies; ++c) {
        RxTransfer t;
        if (rx_.push(f, t)) {
          ++delivered;
          const std::size_t n = t.payload.size();
          ASSERT_GE(n, 8u);
          // The payload's first byte tells which k it came from; every byte must follow.
          for (std::size_t i = 1; i < n; ++i) {
            ASSERT_EQ(t.payload[i], static_cast<std::uint8_t>(t.payload[0] + i));
          }
        }
      }
    }
  }
  EXPECT_GT(delivered, 1500);  // most survive
  EXPECT_GT(rx_.counters().bad_crc, 0u);
  EXPECT_GT(rx_.counters().bad_toggle, 0u);
  expectAccounted();
}

}  // namespace
}  // namespace ssl::hal::dronecan
