// The service's side of systemd's notification protocol (sd_notify): ready, watchdog, status.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "base/result.hpp"

namespace ssl::auv_homing::systemd {

// Each call sends one datagram to $NOTIFY_SOCKET (libsystemd's sd_notify) and returns true
// when it was sent, false when NOTIFY_SOCKET is unset (not started by systemd with
// Type=notify: a no-op, e.g. on a desktop), or an error naming the message and the reason.
// None of them blocks for long (a local datagram), but each is a system call and builds a
// string: call them from a supervising thread at a few Hz, not from the real-time loop.

// "READY=1": start-up is over (devices open, threads running); systemd starts the units
// ordered after this one and the watchdog's clock.
Result<bool> ready();

// "WATCHDOG=1": the service is alive. Send it at least every watchdogInterval() / 2 from the
// code that proves liveness (e.g. only while the control loop meets its deadlines).
Result<bool> watchdog();

// "STATUS=text": one line shown by systemctl status. Newlines are replaced by spaces (the
// protocol is newline-separated).
Result<bool> status(std::string_view text);

// "STOPPING=1": shutdown has begun (thrusters being stopped).
Result<bool> stopping();

// The watchdog period systemd expects pings within (WatchdogSec=, from $WATCHDOG_USEC and
// $WATCHDOG_PID via sd_watchdog_enabled), in ns; nullopt when the watchdog is off or meant
// for another process.
std::optional<std::int64_t> watchdogIntervalNs();

}  // namespace ssl::auv_homing::systemd
