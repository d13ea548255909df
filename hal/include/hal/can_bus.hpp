// CanBus: the interface of one CAN interface (SocketCAN, the simulator, the mock).
#pragma once

#include <cstdint>

#include "hal/can_frame.hpp"
#include "hal/io_result.hpp"

namespace ssl::hal {

// Controller state as ISO 11898 defines it (error counters below 128, 128..255, off).
enum class CanBusState : std::uint8_t { kErrorActive, kErrorPassive, kBusOff };

// Monotonic counters since the bus was opened (they survive a bus-off recovery).
struct CanBusCounters {
  std::uint64_t tx_ok = 0;          // frames accepted by the transmit queue
  std::uint64_t tx_rejected = 0;    // send() refused: queue full (ENOBUFS/EAGAIN) or bus off
  std::uint64_t rx_ok = 0;          // data frames delivered by receive()
  std::uint64_t rx_overflow = 0;    // frames the driver lost before we read them
  std::uint64_t error_frames = 0;   // error frames reported by the controller
  std::uint64_t bus_off_count = 0;  // transitions into kBusOff
};

// Non-blocking and single-threaded: one thread owns a CanBus. Neither call ever waits.
class CanBus {
 public:
  virtual ~CanBus() = default;

  // Queues `frame` for transmission. kWouldBlock: no room now (counted in tx_rejected; the
  // caller drops or retries next cycle, it never spins); kError: the bus is off or failed.
  virtual IoResult send(const CanFrame& frame) = 0;

  // Takes the oldest received data frame into `frame` (timestamp_ns set by the driver,
  // CLOCK_MONOTONIC). kWouldBlock: none pending. Error frames are not returned: they update
  // state() and counters().
  virtual IoResult receive(CanFrame& frame) = 0;

  [[nodiscard]] virtual CanBusState state() const = 0;
  [[nodiscard]] virtual CanBusCounters counters() const = 0;
};

}  // namespace ssl::hal
