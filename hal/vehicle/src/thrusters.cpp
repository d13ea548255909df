// Thrusters: the limiter, the fixed-rate RawCommand schedule, zero on every way out.
#include "hal/vehicle/thrusters.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "hal/dronecan/msg/raw_command.hpp"

namespace ssl::hal {

using dronecan::msg::EscStatus;
using dronecan::msg::RawCommand;

Status Thrusters::validate(const ThrustersConfig& c) {
  if (c.count < 1 || c.count > kMaxThrusters) {
    return Error{"thrusters.count: " + std::to_string(c.count) + " not in 1..8"};
  }
  if (!(c.rate_hz >= 50.0 && c.rate_hz <= 200.0)) {
    return Error{"thrusters.rate_hz: " + std::to_string(c.rate_hz) + " not in 50..200"};
  }
  if (c.priority > dronecan::kMaxPriority) return Error{"thrusters.priority: not in 0..31"};
  if (c.setpoint_timeout_ns <= 0) return Error{"thrusters.setpoint_timeout: must be > 0"};
  for (std::size_t i = 0; i < c.count; ++i) {
    if (!(c.limit[i] >= 0.0f && c.limit[i] <= 1.0f)) {
      return Error{"thrusters.limit[" + std::to_string(i) + "]: not in [0, 1]"};
    }
  }
  return {};
}

Thrusters::Thrusters(dronecan::DroneCanNode& node, const ThrustersConfig& config)
    : node_(node), config_(config), period_ns_(static_cast<std::int64_t>(1e9 / config.rate_hz)) {
  config_.count = std::clamp<std::size_t>(config_.count, 1, kMaxThrusters);
  for (EscTelemetry& e : esc_) e.check = RxCheck(config.status_check);
  (void)node_.subscribe(EscStatus::kType, *this);
}

Thrusters::~Thrusters() {
  // Last words: zero to every ESC (best effort; nothing can be done if the bus refuses).
  (void)send(true, last_now_ns_);
}

void Thrusters::disarm(std::int64_t now_ns) {
  armed_ = false;
  (void)send(true, now_ns);
}

IoResult Thrusters::stop(std::int64_t now_ns) {
  armed_ = false;
  have_setpoint_ = false;
  return send(true, now_ns);
}

void Thrusters::setCommand(std::span<const float> normalized, std::int64_t now_ns) {
  for (std::size_t i = 0; i < config_.count; ++i) {
    const float x = i < normalized.size() ? normalized[i] : 0.0f;
    const float lim = config_.limit[i];
    setpoint_[i] = std::isfinite(x) ? std::clamp(x, -lim, lim) : 0.0f;
  }
  setpoint_t_ns_ = now_ns;
  have_setpoint_ = true;
  if (config_.send_on_new_setpoint && armed_) send_early_ = true;
}

void Thrusters::poll(std::int64_t now_ns) {
  last_now_ns_ = now_ns;
  if (!scheduled_) {
    scheduled_ = true;
    next_send_ns_ = now_ns;
  }
  if (now_ns < next_send_ns_ && send_early_ && armed_ &&
      (!sent_once_ || now_ns - last_send_ns_ >= period_ns_ / 2)) {
    send_early_ = false;
    ++counters_.early_sends;
    (void)send(false, now_ns);
    next_send_ns_ = now_ns + period_ns_;
    return;
  }
  if (now_ns < next_send_ns_) return;
  send_early_ = false;  // the slot sends the newest setpoint anyway
  const bool stale = have_setpoint_ && now_ns - setpoint_t_ns_ > config_.setpoint_timeout_ns;
  if (armed_ && stale) ++counters_.stale_setpoints;
  (void)send(!armed_ || !have_setpoint_ || stale, now_ns);
  next_send_ns_ += period_ns_;
  if (next_send_ns_ <= now_ns) {  // poll() came more than a period late: skip, do not burst
    counters_.missed_slots += static_cast<std::uint64_t>((now_ns - next_send_ns_) / period_ns_ + 1);
    next_send_ns_ = now_ns + period_ns_;
  }
}

IoResult Thrusters::send(bool zero, std::int64_t now_ns) {
  last_send_ns_ = now_ns;
  sent_once_ = true;
  RawCommand rc;
  rc.count = config_.count;
  for (std::size_t i = 0; i < config_.count; ++i) {
    const float x = zero ? 0.0f : (config_.reversed[i] ? -setpoint_[i] : setpoint_[i]);
    // Symmetric range [-8191, 8191]: +-1 maps to the same magnitude both ways.
    rc.cmd[i] = static_cast<std::int16_t>(std::lround(x * static_cast<float>(RawCommand::kMax)));
  }
  const IoResult r = node_.publish(rc, config_.priority, now_ns);
  if (r == IoResult::kOk) {
    ++counters_.commands_sent;
    std::copy_n(rc.cmd.begin(), config_.count, last_cmd_.begin());
  } else {
    ++counters_.send_failures;
  }
  return r;
}

void Thrusters::onTransfer(const dronecan::RxTransfer& transfer) {
  EscStatus status;
  if (!EscStatus::decode(transfer.payload, status)) {
    ++counters_.status_decode_errors;
    return;
  }
  if (status.esc_index >= config_.count) {
    ++counters_.status_bad_index;
    return;
  }
  EscTelemetry& e = esc_[status.esc_index];
  e.seen = true;
  e.status = status;
  e.t_ns = transfer.t_ns;
  e.source_node_id = transfer.source_node_id;
  e.check.onReceived(transfer.t_ns);
}

}  // namespace ssl::hal
