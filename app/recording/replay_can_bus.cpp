// ReplayCanBus: recorded frames in, the service's sends compared with the recorded ones.
#include "recording/replay_can_bus.hpp"

namespace ssl::recording {

void ReplayCanBus::deliver(const hal::CanFrame& frame) { (void)rx_.tryPush(frame); }

void ReplayCanBus::expectSend(const hal::CanFrame& frame) { (void)expected_.tryPush(frame); }

hal::IoResult ReplayCanBus::send(const hal::CanFrame& frame) {
  tx_ok_.fetch_add(1, std::memory_order_relaxed);
  hal::CanFrame want;
  if (!expected_.tryPop(&want)) {
    unrecorded_.fetch_add(1, std::memory_order_relaxed);
    return hal::IoResult::kOk;
  }
  // The log keeps microseconds: compare the send time at that resolution.
  const std::int64_t now_us = clock_.nowNs() / 1000;
  const bool same = frame.sameContent(want) && want.timestamp_ns / 1000 == now_us;
  (same ? as_recorded_ : differing_).fetch_add(1, std::memory_order_relaxed);
  return hal::IoResult::kOk;
}

hal::IoResult ReplayCanBus::receive(hal::CanFrame& frame) {
  if (!rx_.tryPop(&frame)) return hal::IoResult::kWouldBlock;
  rx_ok_.fetch_add(1, std::memory_order_relaxed);
  return hal::IoResult::kOk;
}

hal::CanBusCounters ReplayCanBus::counters() const {
  hal::CanBusCounters c;
  c.tx_ok = tx_ok_.load(std::memory_order_relaxed);
  c.rx_ok = rx_ok_.load(std::memory_order_relaxed);
  c.rx_overflow = rx_.dropped();
  return c;
}

ReplaySendCounters ReplayCanBus::sendCounters() const {
  ReplaySendCounters s;
  s.sent = tx_ok_.load(std::memory_order_relaxed);
  s.as_recorded = as_recorded_.load(std::memory_order_relaxed);
  s.differing = differing_.load(std::memory_order_relaxed);
  s.unrecorded = unrecorded_.load(std::memory_order_relaxed);
  return s;
}

}  // namespace ssl::recording
