// auv-homing.yaml's `telemetry:`: the CSV file and its rate.
#include "config/service/section_readers.hpp"

namespace ssl::config::service_sections {

yaml::Fail readTelemetry(const yaml::Section& root, const Context& ctx, double period_s,
                         TelemetrySection* out) {
  out->rate_hz = 1.0 / period_s;
  if (!root.has("telemetry")) return std::nullopt;
  yaml::Section s;
  if (auto f = root.open("telemetry", {"path", "rate_hz"}, &s)) return f;
  if (auto f = readPath(s, "path", ctx.base_dir, &out->path, true)) return f;
  return s.real("rate_hz", &out->rate_hz, yaml::Range::within(0.01, 1000.0));
}

}  // namespace ssl::config::service_sections
