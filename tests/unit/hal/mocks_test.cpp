// The mocks behave as documented: ordering, faults, counters, buffer ownership.
#include <gtest/gtest.h>

#include "base/image.hpp"
#include "hal/mock/mock_camera.hpp"
#include "hal/mock/mock_can_bus.hpp"
#include "hal/mock/mock_gpio.hpp"

namespace ssl::hal::mock {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(MockCanBus, DeliversInTimeOrderWhenTheClockReachesThem) {
  ManualClock clock;
  MockCanBus bus(clock);
  bus.queueRx(CanFrame::extended(2, {2}, 20 * kMs));
  bus.queueRx(CanFrame::extended(1, {1}, 10 * kMs));
  bus.queueRx(CanFrame::extended(3, {3}, 10 * kMs));
  CanFrame f;
  EXPECT_EQ(bus.receive(f), IoResult::kWouldBlock);
  clock.set(15 * kMs);
  ASSERT_EQ(bus.receive(f), IoResult::kOk);
  EXPECT_EQ(f.id, 1u);  // equal times: queue order
  ASSERT_EQ(bus.receive(f), IoResult::kOk);
  EXPECT_EQ(f.id, 3u);
  EXPECT_EQ(bus.receive(f), IoResult::kWouldBlock);
  clock.set(20 * kMs);
  ASSERT_EQ(bus.receive(f), IoResult::kOk);
  EXPECT_EQ(f.timestamp_ns, 20 * kMs);
  EXPECT_EQ(bus.counters().rx_ok, 3u);
}

TEST(MockCanBus, FaultsAreReproducibleAndCounted) {
  auto run = [](std::uint64_t seed) {
    ManualClock clock(1'000 * kMs);
    MockCanBus bus(clock);
    bus.setFaults({.drop = 0.2,
                   .duplicate = 0.2,
                   .corrupt = 0.2,
                   .late = 0.2,
                   .late_by_ns = 5 * kMs,
                   .seed = seed});
    for (int i = 0; i < 1000; ++i) bus.queueRx(CanFrame::extended(0x100, {0, 0, 0, 0}, 0));
    CanFaultCounters c = bus.faultCounters();
    std::size_t received = 0;
    std::size_t corrupted = 0;
    CanFrame f;
    while (bus.receive(f) == IoResult::kOk) {
      ++received;
      if (f.data[0] != 0 || f.data[1] != 0 || f.data[2] != 0 || f.data[3] != 0) ++corrupted;
    }
    EXPECT_EQ(received, 1000 - c.dropped + c.duplicated);
    EXPECT_GE(corrupted, c.corrupted);  // duplicates of corrupted frames are corrupted too
    return c.dropped * 1000000 + c.duplicated * 1000 + c.corrupted;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(MockCanBus, TxRoomBusOffAndOverflow) {
  ManualClock clock;
  MockCanBus bus(clock, 2, 4);
  bus.setTxRoom(1);
  EXPECT_EQ(bus.send(CanFrame::extended(1, {})), IoResult::kOk);
  EXPECT_EQ(bus.send(CanFrame::extended(2, {})), IoResult::kWouldBlock);
  EXPECT_EQ(bus.counters().tx_rejected, 1u);
  bus.setTxRoom(-1);
  bus.setState(CanBusState::kBusOff);
  EXPECT_EQ(bus.send(CanFrame::extended(3, {})), IoResult::kError);
  EXPECT_EQ(bus.state(), CanBusState::kBusOff);
  bus.setState(CanBusState::kErrorActive);
  EXPECT_EQ(bus.send(CanFrame::extended(4, {})), IoResult::kOk);
  ASSERT_EQ(bus.sent().size(), 2u);
  EXPECT_EQ(bus.sent()[1].id, 4u);
  EXPECT_TRUE(bus.queueRx(CanFrame::extended(5, {})));
  EXPECT_TRUE(bus.queueRx(CanFrame::extended(6, {})));
  EXPECT_FALSE(bus.queueRx(CanFrame::extended(7, {})));
  EXPECT_EQ(bus.counters().rx_overflow, 1u);
  bus.injectErrorFrame();
  EXPECT_EQ(bus.counters().error_frames, 1u);
}

Image<std::uint8_t> frameOf(std::uint8_t value) { return Image<std::uint8_t>(8, 4, value); }

TEST(MockCamera, ServesFramesWithSequenceAndTimestamps) {
  ManualClock clock;
  MockCamera cam(clock, {8, 4, 30.0}, 2);
  cam.queue(frameOf(1).view(), 10 * kMs);
  cam.queue(frameOf(2).view(), 43 * kMs, FrameFault::kNone, 50 * kMs);  // delivered late
  CameraFrame f;
  EXPECT_EQ(cam.acquire(0, f), IoResult::kWouldBlock);
  clock.set(10 * kMs);
  ASSERT_EQ(cam.acquire(0, f), IoResult::kOk);
  EXPECT_EQ(f.sequence, 0u);
  EXPECT_EQ(f.t_capture_ns, 10 * kMs);
  EXPECT_EQ(f.image.at(3, 2), 1);
  EXPECT_EQ(f.image.width, 8);
  cam.release(f);
  EXPECT_EQ(f.image.at(3, 2), 0xCD);  // poisoned: views die with release()
  clock.set(45 * kMs);
  EXPECT_EQ(cam.acquire(0, f), IoResult::kWouldBlock);  // not available before 50 ms
  clock.set(50 * kMs);
  ASSERT_EQ(cam.acquire(0, f), IoResult::kOk);
  EXPECT_EQ(f.t_capture_ns, 43 * kMs);  // the capture time, not the delivery time
  cam.release(f);
  cam.release(f);
  EXPECT_EQ(cam.mockCounters().release_errors, 1u);
  EXPECT_EQ(cam.counters().frames_ok, 2u);
}

TEST(MockCamera, BadFramesAreDroppedAndCounted) {
  ManualClock clock(1000 * kMs);
  MockCamera cam(clock, {8, 4, 30.0}, 2);
  cam.queue(frameOf(1).view(), 1, FrameFault::kErrorFlag);
  cam.queue(frameOf(2).view(), 2, FrameFault::kShort);
  cam.queue(frameOf(3).view(), 3, FrameFault::kWrongSize);
  cam.queue(frameOf(4).view(), 4, FrameFault::kLost);
  cam.queue(frameOf(5).view(), 5);
  CameraFrame f;
  ASSERT_EQ(cam.acquire(0, f), IoResult::kOk);
  EXPECT_EQ(f.image.at(0, 0), 5);
  EXPECT_EQ(f.sequence, 4u);  // four frames consumed a sequence number
  const CameraCounters c = cam.counters();
  EXPECT_EQ(c.dropped_error_flag, 1u);
  EXPECT_EQ(c.dropped_short, 1u);
  EXPECT_EQ(c.dropped_size, 1u);
  EXPECT_EQ(c.frames_ok, 1u);
  cam.release(f);
}

TEST(MockCamera, DuplicateAndCorruptFramesAreDeliveredAsGood) {
  ManualClock clock(1000 * kMs);
  MockCamera cam(clock, {8, 14, 30.0}, 2);
  const Image<std::uint8_t> flat(8, 14, std::uint8_t{9});
  cam.queue(flat.view(), 1, FrameFault::kDuplicate);
  cam.queue(flat.view(), 2, FrameFault::kCorrupt);
  CameraFrame a;
  CameraFrame b;
  ASSERT_EQ(cam.acquire(0, a), IoResult::kOk);
  ASSERT_EQ(cam.acquire(0, b), IoResult::kOk);
  EXPECT_EQ(a.sequence, b.sequence);  // the consumer must notice the repeat
  EXPECT_EQ(a.t_capture_ns, b.t_capture_ns);
  cam.release(a);
  cam.release(b);
  ASSERT_EQ(cam.acquire(0, a), IoResult::kOk);
  EXPECT_EQ(a.sequence, 1u);
  EXPECT_EQ(a.image.at(5, 0), 9);  // clean row
  EXPECT_NE(a.image.at(5, 3), 9);  // garbage row
  EXPECT_EQ(cam.counters().frames_ok, 3u);
  cam.release(a);
}

TEST(MockCamera, DisconnectReopenAndStarvation) {
  ManualClock clock(1000 * kMs);
  MockCamera cam(clock, {8, 4, 30.0}, 1);
  cam.setReconnectAfter(2);
  cam.queue(frameOf(0).view(), 1, FrameFault::kDisconnect);
  cam.queue(frameOf(1).view(), 2);
  cam.queue(frameOf(2).view(), 3);
  CameraFrame f;
  EXPECT_EQ(cam.acquire(0, f), IoResult::kWouldBlock);
  EXPECT_EQ(cam.state(), CameraState::kDisconnected);
  EXPECT_EQ(cam.acquire(0, f), IoResult::kWouldBlock);
  ASSERT_EQ(cam.acquire(0, f), IoResult::kOk);  // reopened on the second poll
  EXPECT_EQ(cam.state(), CameraState::kConnected);
  EXPECT_EQ(cam.counters().reopen_count, 1u);
  CameraFrame g;
  EXPECT_EQ(cam.acquire(0, g), IoResult::kWouldBlock);  // its only buffer is held
  EXPECT_EQ(cam.mockCounters().starved, 1u);
  cam.release(f);
  ASSERT_EQ(cam.acquire(0, g), IoResult::kOk);
  EXPECT_EQ(g.image.at(0, 0), 2);
  cam.release(g);
}

TEST(MockGpio, InputDebouncesAndFails) {
  MockGpioInput in(5 * kMs, false);
  in.bouncyEdge(true, 0, 4, kMs);  // 5 raw edges, settles high at 4 ms
  GpioEvent e;
  EXPECT_EQ(in.poll(8 * kMs, e), IoResult::kWouldBlock);
  ASSERT_EQ(in.poll(9 * kMs, e), IoResult::kOk);
  EXPECT_EQ(e.edge, GpioEdge::kRising);
  bool level = false;
  ASSERT_EQ(in.read(level), IoResult::kOk);
  EXPECT_TRUE(level);
  EXPECT_EQ(in.counters().bounces, 4u);
  in.loseEdges(2);
  EXPECT_EQ(in.counters().event_overflow, 2u);
  in.setFailing(true);
  EXPECT_EQ(in.poll(10 * kMs, e), IoResult::kError);
  EXPECT_EQ(in.read(level), IoResult::kError);
}

TEST(MockGpio, OutputRecordsLevels) {
  MockGpioOutput out;
  EXPECT_EQ(out.set(true), IoResult::kOk);
  EXPECT_EQ(out.set(true), IoResult::kOk);
  EXPECT_EQ(out.set(false), IoResult::kOk);
  EXPECT_FALSE(out.get());
  EXPECT_EQ(out.sets(), 3u);
  EXPECT_EQ(out.transitions(), 2u);
  out.setFailing(true);
  EXPECT_EQ(out.set(true), IoResult::kError);
  EXPECT_FALSE(out.get());
}

}  // namespace
}  // namespace ssl::hal::mock
