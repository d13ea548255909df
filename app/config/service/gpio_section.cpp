// auv-homing.yaml's `gpio:`: the kill switch and leak inputs, the lights and status LED outputs.
#include <string>
#include <utility>

#include "config/service/section_readers.hpp"
#include "yaml/node_text.hpp"

namespace ssl::config::service_sections {
namespace {

using yaml::Fail;
using yaml::Range;
using yaml::Section;

// chip, line (a name, or an offset when it is a number), active_low, bias, debounce_ms.
Fail gpioLine(const Section& m, bool input, drivers::GpioLineConfig* out) {
  if (auto f = m.require({"chip", "line"})) return f;
  if (auto f = m.text("chip", &out->chip)) return f;
  const yaml::Value line = m.value("line");
  long long offset = -1;
  if (line.decode(&offset) && std::in_range<int>(offset)) {
    if (offset < 0 || offset > 65535) {
      return m.bad("line", "an offset must be in 0..65535, got " + line.node().Scalar());
    }
    out->offset = static_cast<int>(offset);
    out->line_name.clear();
  } else if (line.node().IsScalar() && !line.node().Scalar().empty()) {
    out->line_name = line.node().Scalar();
    out->offset = -1;
  } else {
    return line.expected("a line name or offset");
  }
  if (auto f = m.boolean("active_low", &out->active_low)) return f;
  if (auto f = m.choice<drivers::GpioBias>("bias",
                                           {{"as_is", drivers::GpioBias::kAsIs},
                                            {"disabled", drivers::GpioBias::kDisabled},
                                            {"pull_up", drivers::GpioBias::kPullUp},
                                            {"pull_down", drivers::GpioBias::kPullDown}},
                                           &out->bias)) {
    return f;
  }
  if (input) {
    if (auto f = m.millis("debounce_ms", &out->debounce_ns, Range::nonNegative())) return f;
  }
  out->consumer = "auv-homing";
  return std::nullopt;
}

Fail killSwitch(const Section& s, GpioSection* g) {
  Section m;
  if (auto f = s.open(
          "kill_switch",
          {"chip", "line", "active_low", "bias", "debounce_ms", "kill_when_active", "latching"},
          &m)) {
    return f;
  }
  KillSwitchSection k;
  if (auto f = gpioLine(m, true, &k.line)) return f;
  if (auto f = m.boolean("kill_when_active", &k.behaviour.kill_when_active)) return f;
  if (auto f = m.boolean("latching", &k.behaviour.latching)) return f;
  g->kill_switch = k;
  return std::nullopt;
}

Fail leak(const Section& s, GpioSection* g) {
  Section m;
  if (auto f = s.open("leak", {"chip", "line", "active_low", "bias", "debounce_ms"}, &m)) {
    return f;
  }
  drivers::GpioLineConfig line;
  if (auto f = gpioLine(m, true, &line)) return f;
  g->leak = line;
  return std::nullopt;
}

// lights or status_led.
Fail light(const Section& s, const std::string& name, std::optional<LightSection>* out) {
  Section m;
  if (auto f = s.open(
          name, {"chip", "line", "active_low", "bias", "initial_on", "blink_on_ms", "blink_off_ms"},
          &m)) {
    return f;
  }
  LightSection l;
  if (auto f = gpioLine(m, false, &l.line)) return f;
  if (auto f = m.boolean("initial_on", &l.line.initial_active)) return f;
  if (auto f = m.millis("blink_on_ms", &l.pattern.blink_on_ns, Range::positive())) return f;
  if (auto f = m.millis("blink_off_ms", &l.pattern.blink_off_ns, Range::positive())) return f;
  *out = l;
  return std::nullopt;
}

}  // namespace

Fail readGpio(const Section& root, const Context& ctx, GpioSection* out) {
  Section s;
  if (auto f = root.open("gpio", {"kill_switch", "leak", "lights", "status_led"}, &s)) return f;
  if (!ctx.simHal()) {
    if (auto f = s.require({"kill_switch", "leak"})) return f;
  }
  if (s.has("kill_switch")) {
    if (auto f = killSwitch(s, out)) return f;
  }
  if (s.has("leak")) {
    if (auto f = leak(s, out)) return f;
  }
  if (s.has("lights")) {
    if (auto f = light(s, "lights", &out->lights)) return f;
  }
  if (s.has("status_led")) {
    if (auto f = light(s, "status_led", &out->status_led)) return f;
  }
  return std::nullopt;
}

}  // namespace ssl::config::service_sections
