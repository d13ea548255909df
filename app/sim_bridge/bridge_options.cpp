#include "bridge_options.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "cli/option_scanner.hpp"

namespace ssl::sim_bridge {
namespace {

constexpr std::string_view kUsage =
    R"(usage: sim-bridge --world FILE --vehicle FILE --video DEV --can IFACE [--seed N]
                  [--duration S] [--rtf F] [--camera-scale F] [--fps F] [--supersample N]
                  [--gpio-sim DIR [--kill-line N] [--leak-line N] [--lights-line N]]
                  [--event T:ACTION]... [--truth CSV] [--truth-period S] [--log FILE]
                  [--quiet] [--help]

The simulator on the vehicle's real interfaces, for auv-homing with hal: linux: it runs the
world and writes its camera frames into a v4l2loopback device (GREY), plays the vehicle's
DroneCAN nodes (AHRS, pressure, collision ADC, ESCs that apply the RawCommands they hear and
stop on their own timeout) on a SocketCAN interface, drives gpio-sim lines for the kill
switch and the leak sensor and reads the lights line.
  --world FILE      the scenario (sim/scenarios/*.yaml)
  --vehicle FILE    the vehicle (sim/config/starbug.yaml)
  --video DEV       the v4l2loopback node to write frames into (e.g. /dev/video11)
  --can IFACE       the CAN interface of the vehicle's bus (e.g. vcan0)
  --seed N          noise and gusts (default 1)
  --duration S      simulated seconds to run (default 60)
  --rtf F           real-time factor: simulated seconds per wall second (default 1)
  --camera-scale F  scale the camera's size and focal length (0.5: 640x480 -> 320x240)
  --fps F           the camera's frame rate instead of the vehicle file's
  --supersample N   the renderer's samples per pixel per axis instead of the vehicle file's
  --gpio-sim DIR    the gpio-sim chip's sysfs folder (/sys/devices/platform/gpio-sim.0/gpiochipN)
  --kill-line N     its kill switch line (default 0; active high), --leak-line (1), --lights-line (2)
  --event T:ACTION  at simulated time T: kill, unkill, leak, dry, camera_stop, camera_start,
                    nodes_silent, nodes_resume (repeatable)
  --truth CSV       ground truth every --truth-period S (default 0.05)
  --log FILE        the event log (default: standard output)
  --quiet           no progress lines
)";

constexpr std::array<std::pair<Action, const char*>, 8> kActions{{
    {Action::kKill, "kill"},
    {Action::kUnkill, "unkill"},
    {Action::kLeak, "leak"},
    {Action::kDry, "dry"},
    {Action::kCameraStop, "camera_stop"},
    {Action::kCameraStart, "camera_start"},
    {Action::kNodesSilent, "nodes_silent"},
    {Action::kNodesResume, "nodes_resume"},
}};

constexpr std::array<cli::OptionSpec, 20> kOptions{{
    {"--world", true},       {"--vehicle", true},      {"--video", true},
    {"--can", true},         {"--seed", true},         {"--duration", true},
    {"--rtf", true},         {"--camera-scale", true}, {"--fps", true},
    {"--supersample", true}, {"--gpio-sim", true},     {"--kill-line", true},
    {"--leak-line", true},   {"--lights-line", true},  {"--event", true},
    {"--truth", true},       {"--truth-period", true}, {"--log", true},
    {"--quiet", false},      {"--help", false},
}};

std::string bad(std::string_view option, const std::string& value, std::string_view why) {
  return std::string(option) + " '" + value + "': " + std::string(why);
}

}  // namespace

const char* actionName(Action a) {
  for (const auto& [action, name] : kActions) {
    if (action == a) return name;
  }
  return nullptr;
}

std::optional<Action> actionFromName(std::string_view name) {
  for (const auto& [action, n] : kActions) {
    if (name == n) return action;
  }
  return std::nullopt;
}

std::string_view bridgeUsage() { return kUsage; }

ParseOutcome parseBridgeOptions(std::span<const std::string_view> args) {
  BridgeOptions o;
  bool help = false;
  auto positive = [](std::string_view a, const std::string& v,
                     double& out) -> std::optional<std::string> {
    const std::optional<double> d = cli::parseNumber(v);
    if (!d || *d <= 0.0) return bad(a, v, "not a positive number");
    out = *d;
    return std::nullopt;
  };
  auto line = [](std::string_view a, const std::string& v, int& out) -> std::optional<std::string> {
    const std::optional<int> n = cli::parseInt(v);
    if (!n || *n < 0 || *n > 63) return bad(a, v, "not a line offset (0..63)");
    out = *n;
    return std::nullopt;
  };
  const cli::OnOption on_option = [&](std::string_view a,
                                      const std::string& v) -> std::optional<std::string> {
    if (a == "--help") {
      help = true;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--world") {
      o.world = v;
    } else if (a == "--vehicle") {
      o.vehicle = v;
    } else if (a == "--video") {
      o.video = v;
    } else if (a == "--can") {
      o.can = v;
    } else if (a == "--gpio-sim") {
      o.gpio_sim = v;
    } else if (a == "--truth") {
      o.truth = v;
    } else if (a == "--log") {
      o.log = v;
    } else if (a == "--seed") {
      const std::optional<int> n = cli::parseInt(v);
      if (!n || *n < 0) return bad(a, v, "not a seed (an integer >= 0)");
      o.seed = static_cast<std::uint64_t>(*n);
    } else if (a == "--duration") {
      return positive(a, v, o.duration_s);
    } else if (a == "--rtf") {
      if (auto e = positive(a, v, o.rtf)) return e;
      if (o.rtf > 1.0) return bad(a, v, "above 1: the world would run ahead of the service");
    } else if (a == "--camera-scale") {
      if (auto e = positive(a, v, o.camera_scale)) return e;
      if (o.camera_scale > 1.0) return bad(a, v, "above 1");
    } else if (a == "--fps") {
      double f = 0.0;
      if (auto e = positive(a, v, f)) return e;
      o.fps = f;
    } else if (a == "--truth-period") {
      return positive(a, v, o.truth_period_s);
    } else if (a == "--supersample") {
      const std::optional<int> n = cli::parseInt(v);
      if (!n || *n < 1 || *n > 8) return bad(a, v, "not 1..8");
      o.supersample = *n;
    } else if (a == "--kill-line") {
      return line(a, v, o.kill_line);
    } else if (a == "--leak-line") {
      return line(a, v, o.leak_line);
    } else if (a == "--lights-line") {
      return line(a, v, o.lights_line);
    } else if (a == "--event") {
      const std::size_t colon = v.find(':');
      if (colon == std::string::npos) return bad(a, v, "not T:ACTION");
      const std::optional<double> t = cli::parseNumber(std::string_view(v).substr(0, colon));
      if (!t || *t < 0.0) return bad(a, v, "the time is not a number >= 0");
      const std::optional<Action> act = actionFromName(std::string_view(v).substr(colon + 1));
      if (!act) return bad(a, v, "unknown action (see --help)");
      o.events.push_back(Event{*t, *act});
    }
    return std::nullopt;
  };
  ParseOutcome out;
  const Result<std::vector<std::string>> rest = cli::scanOptions(args, kOptions, on_option);
  if (!rest) {
    out.message = rest.error().message;
    return out;
  }
  if (!rest->empty()) {
    out.message = "unexpected argument '" + rest->front() + "'";
    return out;
  }
  if (help) {
    out.help = true;
    out.message = std::string(kUsage);
    return out;
  }
  for (const char* required : {"--world", "--vehicle", "--video", "--can"}) {
    const std::string_view r = required;
    const std::string& v = r == "--world"     ? o.world
                           : r == "--vehicle" ? o.vehicle
                           : r == "--video"   ? o.video
                                              : o.can;
    if (v.empty()) {
      out.message = std::string(required) + " is required";
      return out;
    }
  }
  const bool uses_gpio = std::any_of(o.events.begin(), o.events.end(), [](const Event& e) {
    return e.action == Action::kKill || e.action == Action::kUnkill ||
           e.action == Action::kLeak || e.action == Action::kDry;
  });
  if (uses_gpio && o.gpio_sim.empty()) {
    out.message = "a kill or leak --event needs --gpio-sim";
    return out;
  }
  std::stable_sort(o.events.begin(), o.events.end(),
                   [](const Event& a, const Event& b) { return a.t_s < b.t_s; });
  out.options = std::move(o);
  return out;
}

}  // namespace ssl::sim_bridge
