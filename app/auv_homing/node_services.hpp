// NodeServices: the standard DroneCAN services our node answers (GetNodeInfo, RestartNode,
// param.GetSet, param.ExecuteOpcode) and the LogMessages it sends, on the CAN thread.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string_view>

#include "config/tuning_file.hpp"
#include "control/controller_config.hpp"
#include "control/tunable_param.hpp"
#include "hal/dronecan/msg/log_message.hpp"
#include "hal/dronecan/node.hpp"
#include "param_save_channel.hpp"
#include "rt/spsc_ring.hpp"

namespace ssl::auv_homing {

// What GetNodeInfo reports.
struct NodeIdentity {
  std::string_view name = "org.sslhoming.auv_homing";
  std::uint8_t software_major = 0;
  std::uint8_t software_minor = 0;
  std::uint32_t vcs_commit = 0;  // the build's git commit (first 8 hex digits)
  bool has_vcs_commit = false;
  std::array<std::uint8_t, 16> unique_id{};  // /etc/machine-id's 128 bits; zeros: unknown
};

// A live tuning accepted on the CAN thread, for the controller thread to apply.
struct TuningChange {
  control::TunableParam param = control::TunableParam::kYawKp;
  double value = 0.0;
};
using TuningRing = rt::SpscRing<TuningChange, 16>;

struct NodeServiceCounters {
  std::uint64_t node_info = 0;
  std::uint64_t reads = 0;             // GetSet without a value
  std::uint64_t sets = 0;              // GetSet writes applied
  std::uint64_t refused_armed = 0;     // a write of a parameter not safe live while armed
  std::uint64_t refused_range = 0;     // a value outside the parameter's range (or not finite)
  std::uint64_t refused_type = 0;      // a boolean or string for a number, a fraction for an int
  std::uint64_t refused_busy = 0;      // the controller had not taken the previous changes
  std::uint64_t unknown = 0;           // no parameter by that name or index
  std::uint64_t saves = 0;             // SAVE / ERASE done
  std::uint64_t save_failures = 0;     // SAVE / ERASE refused or failed
  std::uint64_t restarts_refused = 0;  // RestartNode while armed or with a wrong magic number
};

// Every handler bounds its work (a lookup in a table of kTunableCount entries, one encode)
// and never blocks: a save goes to the slow thread through ParamSaveChannel and is answered
// from step() when it is done. Parameters change only when the thrusters are disarmed, or
// when the table marks them safe live (control/tunable_param.hpp); a refused write is
// answered with the value unchanged (param.GetSet has no error code) and logged.
class NodeServices final : public hal::dronecan::ServiceHandler {
 public:
  // `configured` is the configuration's controller section (the ranges and the defaults),
  // `tuning` the saved values over it (the current ones). `changes` and `save` outlive this.
  NodeServices(hal::dronecan::DroneCanNode& node, const control::ControllerConfig& configured,
               const config::TuningValues& tuning, const NodeIdentity& identity, bool can_save,
               TuningRing& changes, ParamSaveChannel& save);

  // Serves the four types on the node. False if the node refused one (a set-up bug).
  bool serveAll();

  // CAN thread, every step: whether the thrusters are armed now.
  void setArmed(bool armed) { armed_ = armed; }
  // CAN thread, every step: answers a save the slow thread has finished.
  void step(std::int64_t now_ns);
  // Sends a LogMessage (source "auv_homing"); failures are the node's counters.
  void log(hal::dronecan::msg::LogMessage::Level level, std::string_view text, std::int64_t now_ns);

  std::size_t onRequest(const hal::dronecan::RxTransfer& request,
                        const hal::dronecan::ServiceCall& call,
                        std::span<std::uint8_t> response) override;

  // An accepted RestartNode: the runner ends the run and the program exits for systemd to
  // start it again (any thread may read it).
  [[nodiscard]] bool restartRequested() const { return restart_.load(std::memory_order_acquire); }
  [[nodiscard]] const NodeServiceCounters& counters() const { return counters_; }
  // The current value of `p` as the CAN thread knows it (tests).
  [[nodiscard]] double value(control::TunableParam p) const {
    return values_.value[static_cast<std::size_t>(p)];
  }

 private:
  std::size_t nodeInfo(std::span<std::uint8_t> response, std::int64_t now_ns);
  std::size_t restart(const hal::dronecan::RxTransfer& request, std::span<std::uint8_t> response);
  std::size_t getSet(const hal::dronecan::RxTransfer& request, std::int64_t now_ns,
                     std::span<std::uint8_t> response);
  std::size_t executeOpcode(const hal::dronecan::RxTransfer& request,
                            const hal::dronecan::ServiceCall& call,
                            std::span<std::uint8_t> response);
  // The parameter at GetSet's index (the present ones, in the table's order).
  [[nodiscard]] int paramAt(std::size_t index) const;
  // Applies a write; the reason it was refused, or nullptr.
  const char* write(control::TunableParam p, double x);

  hal::dronecan::DroneCanNode& node_;
  NodeIdentity identity_;
  bool can_save_;
  TuningRing& changes_;
  ParamSaveChannel& save_;
  config::TuningValues defaults_;  // the configuration's values
  config::TuningValues values_;    // the current ones
  std::array<control::TunableRange, control::kTunableCount> ranges_{};
  std::array<int, control::kTunableCount> present_{};  // GetSet index -> TunableParam
  std::size_t n_present_ = 0;
  bool armed_ = true;  // until told otherwise: refuse what is not safe live
  bool save_pending_ = false;
  hal::dronecan::ServiceCall save_call_;
  std::atomic<bool> restart_{false};
  NodeServiceCounters counters_;
};

}  // namespace ssl::auv_homing
