// ReplayCanBus: recorded received frames behind hal::CanBus; the service's sends checked, dropped.
#pragma once

#include <atomic>
#include <cstdint>

#include "hal/can_bus.hpp"
#include "hal/clock.hpp"
#include "rt/spsc_ring.hpp"

namespace ssl::recording {

// How the replayed service's sends compare with the recorded ones: the i-th frame sent is
// compared with the i-th recorded 'T' line, content and time (to the log's microsecond).
// Exact in lock-step replays of lock-step recordings; in paced replays the times differ,
// so only `sent` and `recorded` mean much there.
struct ReplaySendCounters {
  std::uint64_t sent = 0;         // frames the service sent (all accepted, then dropped)
  std::uint64_t as_recorded = 0;  // same content and time as the recorded send
  std::uint64_t differing = 0;    // another frame, or the same at another time
  std::uint64_t unrecorded = 0;   // sent when no recorded send was left to compare with
};

// The bus of a replay. The feeder queues what the recording says the bus received
// (deliver(), at its time) and what the service sent then (expectSend()); the service's
// receive() takes the former in order, its send() is accepted, compared with the latter and
// dropped (no vehicle to hear it). The state is always error-active. The feeder and the
// service may be different threads (two SPSC rings); a full ring drops and counts.
class ReplayCanBus final : public hal::CanBus {
 public:
  static constexpr std::size_t kQueue = 2048;

  explicit ReplayCanBus(const hal::Clock& clock) : clock_(clock) {}

  // Feeder side.
  void deliver(const hal::CanFrame& frame);
  void expectSend(const hal::CanFrame& frame);

  hal::IoResult send(const hal::CanFrame& frame) override;
  hal::IoResult receive(hal::CanFrame& frame) override;
  [[nodiscard]] hal::CanBusState state() const override { return hal::CanBusState::kErrorActive; }
  [[nodiscard]] hal::CanBusCounters counters() const override;
  // Exact once the service's CAN thread has stopped.
  [[nodiscard]] ReplaySendCounters sendCounters() const;
  // Recorded sends the feeder could not queue (the service fell that far behind).
  [[nodiscard]] std::uint64_t expectedDropped() const { return expected_.dropped(); }

 private:
  const hal::Clock& clock_;
  rt::SpscRing<hal::CanFrame, kQueue> rx_;        // feeder -> service
  rt::SpscRing<hal::CanFrame, kQueue> expected_;  // feeder -> service
  std::atomic<std::uint64_t> rx_ok_{0};
  std::atomic<std::uint64_t> tx_ok_{0};
  std::atomic<std::uint64_t> as_recorded_{0};
  std::atomic<std::uint64_t> differing_{0};
  std::atomic<std::uint64_t> unrecorded_{0};
};

}  // namespace ssl::recording
