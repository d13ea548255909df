// BusObserver: what the bridge hears of the service on the CAN bus: its thruster commands and
// its state changes (DroneCAN LogMessage), with their kernel timestamps.
#pragma once

#include <cstdint>
#include <string>

#include "hal/can_bus.hpp"
#include "hal/dronecan/transfer_receiver.hpp"

namespace ssl::sim_bridge {

// A state change the service logged: "state HOME -> SAFE (kill_switch)".
struct StateChange {
  std::int64_t t_ns = 0;  // the LogMessage's first frame (CLOCK_MONOTONIC)
  std::string text;       // after "state "
  std::string to;         // the new state's name ("SAFE")
};

// Feeds on every frame the service sends (the bridge's SocketCAN socket sees them all).
// Single-threaded; allocates only for a state change (rare).
class BusObserver {
 public:
  explicit BusObserver(std::uint8_t service_node_id);

  // Returns true when `frame` completed a LogMessage "state ..." (then see lastChange()).
  bool push(const hal::CanFrame& frame);

  [[nodiscard]] std::uint64_t rawCommands() const { return raw_commands_; }
  [[nodiscard]] std::int64_t lastCommandNs() const { return last_command_ns_; }
  [[nodiscard]] bool lastCommandZero() const { return last_zero_; }
  // The first all-zero RawCommand at or after `since_ns`, or -1 (reset by watchZeroFrom()).
  void watchZeroFrom(std::int64_t since_ns) {
    zero_since_ns_ = since_ns;
    first_zero_ns_ = -1;
  }
  [[nodiscard]] std::int64_t firstZeroNs() const { return first_zero_ns_; }
  [[nodiscard]] const StateChange& lastChange() const { return last_change_; }
  [[nodiscard]] const std::string& state() const { return last_change_.to; }

 private:
  std::uint8_t service_node_id_;
  hal::dronecan::TransferReceiver rx_;
  std::uint64_t raw_commands_ = 0;
  std::int64_t last_command_ns_ = -1;
  bool last_zero_ = true;
  std::int64_t zero_since_ns_ = -1;
  std::int64_t first_zero_ns_ = -1;
  StateChange last_change_{0, "", "SEARCH"};
};

}  // namespace ssl::sim_bridge
