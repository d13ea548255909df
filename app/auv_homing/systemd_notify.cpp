// sd_notify wrappers: one datagram per call, a no-op outside systemd, errors as values.
#include "auv_homing/systemd_notify.hpp"

#include <systemd/sd-daemon.h>

#include <string>

#include "drivers/sys_error.hpp"

namespace ssl::auv_homing::systemd {
namespace {

Result<bool> send(const std::string& message) {
  // unset_environment = 0: the watchdog and later notifications need NOTIFY_SOCKET too.
  const int rc = ::sd_notify(0, message.c_str());
  if (rc > 0) return true;
  if (rc == 0) return false;  // NOTIFY_SOCKET unset
  std::string shown = message.substr(0, message.find('\n'));
  return Error{"sd_notify(" + shown + ") failed: " + drivers::errnoText(-rc)};
}

}  // namespace

Result<bool> ready() { return send("READY=1"); }

Result<bool> watchdog() { return send("WATCHDOG=1"); }

Result<bool> status(std::string_view text) {
  std::string line(text);
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return send("STATUS=" + line);
}

Result<bool> stopping() { return send("STOPPING=1"); }

std::optional<std::int64_t> watchdogIntervalNs() {
  std::uint64_t usec = 0;
  if (::sd_watchdog_enabled(0, &usec) <= 0 || usec == 0) return std::nullopt;
  return static_cast<std::int64_t>(usec) * 1000;
}

}  // namespace ssl::auv_homing::systemd
