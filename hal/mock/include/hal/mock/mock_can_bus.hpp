// MockCanBus: a scriptable CanBus for tests: queued rx frames, captured tx, fault injection.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "hal/can_bus.hpp"
#include "hal/clock.hpp"

namespace ssl::hal::mock {

// Faults applied to each frame given to queueRx(), drawn from a seeded generator so a test
// is reproducible. Probabilities are independent, in [0, 1].
struct CanFaults {
  double drop = 0.0;       // the frame never arrives
  double duplicate = 0.0;  // it arrives twice
  double corrupt = 0.0;    // one bit of one data byte flipped (the tail byte included)
  double late = 0.0;       // it arrives late_by_ns after its time (and after later frames)
  std::int64_t late_by_ns = 0;
  std::uint64_t seed = 1;
};

struct CanFaultCounters {
  std::uint64_t dropped = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t delayed = 0;
};

// Frames are delivered by receive() once the clock reaches their timestamp_ns, earliest
// first, with timestamp_ns as the reception time. Memory is reserved at construction:
// receive() and send() never allocate.
class MockCanBus final : public CanBus {
 public:
  explicit MockCanBus(const Clock& clock, std::size_t rx_capacity = 4096,
                      std::size_t tx_capacity = 4096);

  // Scripting the receive side. False (and rx_overflow counted) when the queue is full.
  bool queueRx(const CanFrame& frame);
  void setFaults(const CanFaults& faults);
  [[nodiscard]] const CanFaultCounters& faultCounters() const { return faults_done_; }
  [[nodiscard]] std::size_t pendingRx() const { return rx_.size(); }

  // The transmit side: every accepted frame is captured (up to tx_capacity, then the oldest
  // are kept and the rest counted in txCaptureOverflow()).
  [[nodiscard]] std::span<const CanFrame> sent() const { return tx_; }
  void clearSent() { tx_.clear(); }
  [[nodiscard]] std::uint64_t txCaptureOverflow() const { return tx_capture_overflow_; }
  // Accept at most `frames` more before send() returns kWouldBlock (a full kernel queue),
  // until the limit is raised again; a negative value removes the limit.
  void setTxRoom(long frames) { tx_room_ = frames; }

  // Bus state: bus-off makes send() fail; recovery returns to error-active.
  void setState(CanBusState state);
  void injectErrorFrame() { ++counters_.error_frames; }
  void setReceiveFailing(bool failing) { receive_failing_ = failing; }

  IoResult send(const CanFrame& frame) override;
  IoResult receive(CanFrame& frame) override;
  [[nodiscard]] CanBusState state() const override { return state_; }
  [[nodiscard]] CanBusCounters counters() const override { return counters_; }

 private:
  struct Pending {
    CanFrame frame;
    std::uint64_t order = 0;  // FIFO among equal times
  };
  bool push(const CanFrame& frame);
  double uniform();

  const Clock& clock_;
  std::size_t rx_capacity_;
  std::size_t tx_capacity_;
  std::vector<Pending> rx_;
  std::vector<CanFrame> tx_;
  std::uint64_t order_ = 0;
  CanFaults faults_;
  CanFaultCounters faults_done_;
  std::uint64_t rng_state_ = 1;
  long tx_room_ = -1;
  bool receive_failing_ = false;
  CanBusState state_ = CanBusState::kErrorActive;
  CanBusCounters counters_;
  std::uint64_t tx_capture_overflow_ = 0;
};

}  // namespace ssl::hal::mock
