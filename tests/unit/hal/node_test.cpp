// DroneCanNode on a MockCanBus: publishing (transfer ids, incomplete transfers), routing,
// heartbeat; NodeMonitor; faults injected by the mock are rejected and counted.
#include "hal/dronecan/node.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "hal/dronecan/can_id.hpp"
#include "hal/dronecan/msg/node_status.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/node_monitor.hpp"
#include "hal/dronecan/tail_byte.hpp"
#include "hal/mock/mock_can_bus.hpp"

namespace ssl::hal::dronecan {
namespace {

constexpr std::int64_t kMs = 1'000'000;

struct Recorder final : TransferHandler {
  std::vector<RxTransfer> transfers;
  std::vector<std::vector<std::uint8_t>> payloads;
  void onTransfer(const RxTransfer& t) override {
    transfers.push_back(t);
    payloads.emplace_back(t.payload.begin(), t.payload.end());
  }
};

msg::RawCommand command(std::size_t n, std::int16_t v) {
  msg::RawCommand rc;
  rc.count = n;
  for (std::size_t i = 0; i < n; ++i) rc.cmd[i] = static_cast<std::int16_t>(v + i);
  return rc;
}

// Moves the frames one bus sent into another bus's receive queue (a shared wire).
void wire(mock::MockCanBus& from, mock::MockCanBus& to) {
  for (const CanFrame& f : from.sent()) to.queueRx(f);
  from.clearSent();
}

TEST(DroneCanNode, PublishesWithIncrementingTransferIdsPerType) {
  ManualClock clock;
  mock::MockCanBus bus(clock);
  DroneCanNode node(bus, {.node_id = 10});
  ASSERT_TRUE(node.valid());
  for (int i = 0; i < 33; ++i) {
    ASSERT_EQ(node.publish(command(4, 0), 8, 0), IoResult::kOk);
  }
  ASSERT_EQ(bus.sent().size(), 33u);
  for (std::size_t i = 0; i < 33; ++i) {
    const CanFrame& f = bus.sent()[i];
    EXPECT_EQ(f.id, messageCanId(8, 1030, 10));
    EXPECT_EQ(TailByte::parse(f.data[f.dlc - 1]).transfer_id, i % 32);  // wraps at 32
  }
  // Another type has its own counter, starting at 0.
  bus.clearSent();
  msg::NodeStatus ns;
  ASSERT_EQ(node.publish(ns, 20, 0), IoResult::kOk);
  EXPECT_EQ(TailByte::parse(bus.sent()[0].data[7]).transfer_id, 0);
  EXPECT_EQ(node.counters().tx_transfers, 34u);
}

TEST(DroneCanNode, RefusedFrameCutsTheTransferAndIsCounted) {
  ManualClock clock;
  mock::MockCanBus bus(clock);
  DroneCanNode node(bus, {.node_id = 10});
  bus.setTxRoom(2);  // an 8-thruster command needs 3 frames
  EXPECT_EQ(node.publish(command(8, 0), 8, 0), IoResult::kWouldBlock);
  EXPECT_EQ(node.counters().tx_incomplete, 1u);
  EXPECT_EQ(bus.counters().tx_rejected, 1u);
  bus.setState(CanBusState::kBusOff);
  bus.setTxRoom(-1);
  EXPECT_EQ(node.publish(command(4, 0), 8, 0), IoResult::kError);
  EXPECT_EQ(bus.counters().bus_off_count, 1u);
  msg::RawCommand bad;
  bad.count = 21;
  EXPECT_EQ(node.publish(bad, 8, 0), IoResult::kError);
  EXPECT_EQ(node.counters().tx_encode_errors, 1u);
}

TEST(DroneCanNode, RoutesTransfersToSubscribersAcrossAWire) {
  ManualClock clock;
  mock::MockCanBus bus_a(clock);
  mock::MockCanBus bus_b(clock);
  DroneCanNode a(bus_a, {.node_id = 10});
  DroneCanNode b(bus_b, {.node_id = 20});
  Recorder rec;
  ASSERT_TRUE(b.subscribe(msg::RawCommand::kType, rec));
  for (int i = 0; i < 5; ++i)
    ASSERT_EQ(a.publish(command(8, 100), 8, clock.nowNs()), IoResult::kOk);
  wire(bus_a, bus_b);
  b.poll(clock.nowNs());
  ASSERT_EQ(rec.transfers.size(), 5u);
  msg::RawCommand back;
  ASSERT_TRUE(msg::RawCommand::decode(rec.payloads[4], back));
  EXPECT_EQ(back.count, 8u);
  EXPECT_EQ(back.cmd[7], 107);
  EXPECT_EQ(rec.transfers[4].source_node_id, 10);
}

TEST(DroneCanNode, HeartbeatIsPeriodicAndMonitored) {
  ManualClock clock;
  mock::MockCanBus bus_a(clock);
  mock::MockCanBus bus_b(clock);
  DroneCanNode a(bus_a, {.node_id = 10, .heartbeat_period_ns = 500 * kMs});
  DroneCanNode b(bus_b, {.node_id = 20});
  NodeMonitor monitor;
  ASSERT_TRUE(b.subscribe(msg::NodeStatus::kType, monitor));
  a.setMode(msg::NodeMode::kOperational);
  a.setHealth(msg::NodeHealth::kWarning);
  int heartbeats = 0;
  for (std::int64_t t = 0; t <= 2600 * kMs; t += 100 * kMs) {
    clock.set(t);
    a.poll(t);
    heartbeats += static_cast<int>(bus_a.sent().size());
    wire(bus_a, bus_b);
    b.poll(t);
  }
  EXPECT_EQ(heartbeats, 6);  // t = 0, 0.5, 1.0, 1.5, 2.0, 2.5 s
  EXPECT_TRUE(monitor.isOnline(10, clock.nowNs()));
  EXPECT_EQ(monitor.entry(10).status.uptime_sec, 2u);
  EXPECT_EQ(monitor.entry(10).status.health, msg::NodeHealth::kWarning);
  EXPECT_EQ(monitor.entry(10).status.mode, msg::NodeMode::kOperational);
  EXPECT_FALSE(monitor.isOnline(11, clock.nowNs()));
  // Silent for more than 3 s: offline.
  EXPECT_FALSE(monitor.isOnline(10, clock.nowNs() + 3001 * kMs));
}

TEST(DroneCanNode, NodeMonitorCountsRestarts) {
  NodeMonitor monitor;
  auto feed = [&](std::uint32_t uptime, std::int64_t t) {
    msg::NodeStatus ns;
    ns.uptime_sec = uptime;
    std::array<std::uint8_t, 8> buf{};
    const std::size_t n = ns.encode(buf);
    monitor.onTransfer({TransferKind::kMessage, 341, 30, 20, 0, t, {buf.data(), n}});
  };
  feed(100, 0);
  feed(101, kMs);
  feed(0, 2 * kMs);  // rebooted
  EXPECT_EQ(monitor.entry(30).restarts, 1u);
  const std::array<std::uint8_t, 3> short_payload{};
  monitor.onTransfer({TransferKind::kMessage, 341, 30, 20, 0, 0, short_payload});
  EXPECT_EQ(monitor.decodeErrors(), 1u);
}

TEST(DroneCanNode, InjectedFaultsAreRejectedAndCountedNeverDeliveredWrong) {
  ManualClock clock;
  mock::MockCanBus bus_a(clock);
  mock::MockCanBus bus_b(clock);
  DroneCanNode a(bus_a, {.node_id = 10});
  DroneCanNode b(bus_b, {.node_id = 20});
  Recorder rec;
  ASSERT_TRUE(b.subscribe(msg::RawCommand::kType, rec));
  bus_b.setFaults({.drop = 0.05,
                   .duplicate = 0.05,
                   .corrupt = 0.0,
                   .late = 0.05,
                   .late_by_ns = 3 * kMs,
                   .seed = 7});
  const int kTransfers = 500;
  for (int k = 0; k < kTransfers; ++k) {
    clock.set(k * kMs);
    ASSERT_EQ(a.publish(command(8, static_cast<std::int16_t>(k)), 8, clock.nowNs()), IoResult::kOk);
    wire(bus_a, bus_b);
    b.poll(clock.nowNs());
  }
  clock.advance(10 * kMs);
  b.poll(clock.nowNs());
  const mock::CanFaultCounters& f = bus_b.faultCounters();
  EXPECT_GT(f.dropped, 0u);
  EXPECT_GT(f.duplicated, 0u);
  EXPECT_GT(f.delayed, 0u);
  // Every delivered command is one that was sent, each at most once, intact.
  std::vector<bool> seen(kTransfers, false);
  for (const auto& p : rec.payloads) {
    msg::RawCommand rc;
    ASSERT_TRUE(msg::RawCommand::decode(p, rc));
    ASSERT_EQ(rc.count, 8u);
    const int k = rc.cmd[0];
    ASSERT_GE(k, 0);
    ASSERT_LT(k, kTransfers);
    for (std::size_t i = 1; i < 8; ++i) ASSERT_EQ(rc.cmd[i], k + static_cast<int>(i));
    EXPECT_FALSE(seen[static_cast<std::size_t>(k)]) << "delivered twice: " << k;
    seen[static_cast<std::size_t>(k)] = true;
  }
  EXPECT_GT(rec.payloads.size(), 300u);
  EXPECT_LT(rec.payloads.size(), static_cast<std::size_t>(kTransfers));
  const RxCounters& c = b.rxCounters();
  EXPECT_GT(c.rejectedFrames(), 0u);
  EXPECT_EQ(c.frames, c.transfers + c.in_progress_frames + c.ignored_foreign + c.ignored_type +
                          c.ignored_service + c.rejectedFrames());
}

TEST(DroneCanNode, ReceiveErrorsAreCountedAndPollIsBounded) {
  ManualClock clock;
  mock::MockCanBus bus(clock);
  DroneCanNode node(bus, {.node_id = 20, .max_frames_per_poll = 10});
  for (int i = 0; i < 25; ++i) bus.queueRx(CanFrame::standard(0x100, {1}));
  EXPECT_EQ(node.poll(0), 10u);
  EXPECT_EQ(node.poll(0), 10u);
  EXPECT_EQ(node.poll(0), 5u);
  bus.setReceiveFailing(true);
  EXPECT_EQ(node.poll(0), 0u);
  EXPECT_EQ(node.counters().rx_bus_errors, 1u);
  EXPECT_FALSE(DroneCanNode(bus, {.node_id = 0}).valid());
  EXPECT_FALSE(DroneCanNode(bus, {.node_id = 126}).valid());
}

}  // namespace
}  // namespace ssl::hal::dronecan
