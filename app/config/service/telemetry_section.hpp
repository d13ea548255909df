// TelemetrySection: auv-homing.yaml's `telemetry:` (CSV path and rate).
#pragma once

#include <string>

namespace ssl::config {

struct TelemetrySection {
  std::string path;      // CSV (absolute once loaded; strftime patterns allowed); empty: none
  double rate_hz = 0.0;  // rows per second; the controller's rate (1 / period_s) when absent
};

}  // namespace ssl::config
