// The sim-bridge command line: the world, the devices it plays, the pace, the fault schedule.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.hpp"

namespace ssl::sim_bridge {

// What a scheduled event does (--event T:ACTION).
enum class Action : std::uint8_t {
  kKill,          // the kill switch line goes active (gpio-sim pull-up)
  kUnkill,        // and back
  kLeak,          // the leak line goes active
  kDry,           // and back
  kCameraStop,    // no more frames are written (the camera's cable is pulled)
  kCameraStart,   // frames again
  kNodesSilent,   // every simulated node stops: no sensor data, no heartbeats, ESCs deaf
  kNodesResume,   // and back
};

struct Event {
  double t_s = 0.0;  // simulated time
  Action action = Action::kKill;
};

// The action's name on the command line ("kill", "camera_stop"...), nullptr if unknown.
const char* actionName(Action a);
std::optional<Action> actionFromName(std::string_view name);

struct BridgeOptions {
  std::string world;    // sim/scenarios/*.yaml (app/sim_io's world format)
  std::string vehicle;  // sim/config/starbug.yaml
  std::uint64_t seed = 1;
  double duration_s = 60.0;
  // Simulated seconds per wall-clock second. 1 keeps the service's clock and the world's
  // together; below 1 the world runs slower than the service's clock (see main.cpp).
  double rtf = 1.0;
  // The camera as the vehicle file has it, unless: its intrinsics scaled (0.5: 640x480 ->
  // 320x240 with half the focal length), its frame rate, its supersampling.
  double camera_scale = 1.0;
  std::optional<double> fps;
  std::optional<int> supersample;
  std::string video;          // the v4l2loopback node written to ("/dev/video11")
  std::string can;            // the SocketCAN interface of the vehicle's bus ("vcan0")
  std::string gpio_sim;       // /sys/devices/platform/gpio-sim.0/gpiochipN ("": no GPIO)
  int kill_line = 0;          // gpio-sim offsets
  int leak_line = 1;
  int lights_line = 2;
  std::vector<Event> events;  // in time order
  std::string truth;          // ground truth CSV, every truth_period_s ("": none)
  double truth_period_s = 0.05;
  std::string log;            // event log (faults applied, states heard, ESC timeouts); "": stdout
  bool quiet = false;
};

// Parses argv[1..]. An error names the option and the value; "help" is an Error whose
// message is the usage text with help_requested set.
struct ParseOutcome {
  std::optional<BridgeOptions> options;
  std::string message;  // the error, or the usage for --help
  bool help = false;
};
ParseOutcome parseBridgeOptions(std::span<const std::string_view> args);

std::string_view bridgeUsage();

}  // namespace ssl::sim_bridge
