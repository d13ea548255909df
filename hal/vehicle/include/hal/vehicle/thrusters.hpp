// Thrusters: DroneCAN ESCs driven with esc.RawCommand at a fixed rate, monitored by esc.Status.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "base/result.hpp"
#include "base/vehicle_limits.hpp"
#include "hal/dronecan/msg/esc_status.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/rx_check.hpp"

namespace ssl::hal {

struct ThrustersConfig {
  std::size_t count = 4;   // thrusters = RawCommand entries (ESC indices 0..count-1)
  double rate_hz = 100.0;  // RawCommand rate, 50..200 Hz
  // A new setpoint goes out at once instead of waiting for its slot (up to a period, 10 ms
  // at 100 Hz, of the frame-to-thruster latency), as ArduPilot sends esc.RawCommand when its
  // main loop pushes the outputs; the fixed-rate slots stay as the keep-alive. At most one
  // such early send per half period, so the bus load stays below twice rate_hz. Off by
  // default (a fixed command rate, which every ESC accepts); the vehicle's configuration
  // turns it on. Why not on for the simulated runs too: with it, scenario D seed 3 touches
  // nothing (LOST at 17.5 s): inside the blind range a lone pattern half out of the image put
  // the estimate 0.19 m off at 0.85 m, and the sway (-12.9 N) and depth (0.17 m shallower)
  // of that last sighting, held blind, slid the nose past the board's edge. Treating the
  // whole blind range as blind fixed seed 3 (0.066 m) but moved seed 1 to 0.110 m (see
  // docs/measurements.md, Closed-loop scenarios: early send).
  bool send_on_new_setpoint = false;
  std::uint8_t priority = 8;  // high: setpoints must not wait behind telemetry
  // A setpoint older than this is replaced by zero: the controller died or stalled.
  std::int64_t setpoint_timeout_ns = 200'000'000;
  // Output limiter, per thruster: |command| <= limit (0..1); reversed flips the sign
  // (propeller handedness, mounting).
  std::array<float, ssl::kMaxThrusters> limit{1, 1, 1, 1, 1, 1, 1, 1};
  std::array<bool, ssl::kMaxThrusters> reversed{};
  // esc.Status from each ESC (typically 10 Hz or more).
  RxCheckConfig status_check{100'000'000, 500'000'000, 1.5};
};

struct ThrustersCounters {
  std::uint64_t commands_sent = 0;    // RawCommand transfers fully queued
  std::uint64_t send_failures = 0;    // refused by the bus (would block or error)
  std::uint64_t missed_slots = 0;     // send slots skipped because poll() came too late
  std::uint64_t early_sends = 0;      // new setpoints sent at once, before their slot
  std::uint64_t stale_setpoints = 0;  // sends where the setpoint had timed out
  std::uint64_t status_decode_errors = 0;
  std::uint64_t status_bad_index = 0;  // esc.Status for an index we do not drive
};

// The thrusters are commanded to zero unless armed with a fresh setpoint: on disarm and
// stop() a zero command goes out at once, and the destructor sends a last zero command.
// While disarmed the zero command keeps going at the configured rate, so the ESCs see a
// live bus (most ESCs treat silence as "keep the last command" for a while).
class Thrusters final : public dronecan::TransferHandler {
 public:
  static constexpr auto kMaxThrusters = static_cast<std::size_t>(ssl::kMaxThrusters);

  struct EscTelemetry {
    bool seen = false;
    dronecan::msg::EscStatus status;
    std::int64_t t_ns = 0;
    std::uint8_t source_node_id = 0;
    RxCheck check;
  };

  // Checks the configuration (count 1..8, rate 50..200 Hz, limits in [0, 1]).
  static Status validate(const ThrustersConfig& config);

  // Subscribes to esc.Status on `node`. The configuration must be valid (validate()).
  Thrusters(dronecan::DroneCanNode& node, const ThrustersConfig& config);
  ~Thrusters() override;
  Thrusters(const Thrusters&) = delete;
  Thrusters& operator=(const Thrusters&) = delete;

  void arm() { armed_ = true; }
  // Disarms and sends zero at once.
  void disarm(std::int64_t now_ns);
  [[nodiscard]] bool armed() const { return armed_; }

  // Setpoints in [-1, 1], one per thruster (missing entries are zero, extra ignored, NaN
  // is zero); clamped to the limiter. Effective until setpoint_timeout_ns after now_ns.
  // With send_on_new_setpoint (and armed), the next poll() sends it at once when the last
  // command went out at least half a period before; the keep-alive slots then restart.
  void setCommand(std::span<const float> normalized, std::int64_t now_ns);

  // Sends the RawCommand when its slot is due. Call it at least at the command rate.
  void poll(std::int64_t now_ns);

  // Zero now, and disarm. Returns what the bus said.
  IoResult stop(std::int64_t now_ns);

  // The int14 values of the last command sent.
  [[nodiscard]] std::span<const std::int16_t> lastCommand() const {
    return {last_cmd_.data(), config_.count};
  }
  [[nodiscard]] const EscTelemetry& esc(std::size_t index) const { return esc_[index]; }
  [[nodiscard]] const ThrustersCounters& counters() const { return counters_; }
  [[nodiscard]] const ThrustersConfig& config() const { return config_; }

  void onTransfer(const dronecan::RxTransfer& transfer) override;

 private:
  IoResult send(bool zero, std::int64_t now_ns);

  dronecan::DroneCanNode& node_;
  ThrustersConfig config_;
  std::int64_t period_ns_;
  bool armed_ = false;
  std::array<float, kMaxThrusters> setpoint_{};
  std::int64_t setpoint_t_ns_ = 0;
  bool have_setpoint_ = false;
  std::array<std::int16_t, kMaxThrusters> last_cmd_{};
  std::int64_t next_send_ns_ = 0;
  bool scheduled_ = false;
  bool send_early_ = false;        // a new setpoint waits for poll() to send it at once
  std::int64_t last_send_ns_ = 0;  // the last send attempt (for the half-period gap)
  bool sent_once_ = false;
  std::int64_t last_now_ns_ = 0;
  std::array<EscTelemetry, kMaxThrusters> esc_{};
  ThrustersCounters counters_;
};

}  // namespace ssl::hal
