// auv-homing's command line: the usage text and the parser.
#include "command_line.hpp"

#include <array>
#include <iostream>
#include <optional>

#include "cli/option_scanner.hpp"

namespace ssl::auv_homing {
namespace {

constexpr const char* kUsage =
    "usage: auv-homing [--config FILE] [--check-config] [--world FILE] [--vehicle FILE]\n"
    "                  [--lockstep | --realtime] [--duration S] [--seed N] [--telemetry CSV]\n"
    "                  [--record DIR [--record-every N] [--record-format png|raw]]\n"
    "                  [--replay DIR [--as-fast-as-possible]] [--insecure-files] [--quiet]\n"
    "                  [--help] [--version]\n"
    "\n"
    "The homing service: search, align, home, dock. On the vehicle (hal: linux) or against\n"
    "the built-in simulator (hal: sim), as the configuration file says.\n"
    "  --config FILE    the configuration (default: " SSL_DEFAULT_CONFIG
    ")\n"
    "  --check-config   load and check the configuration, print what it says, exit\n"
    "  --world FILE     simulator: the scenario (sim/config/tank.yaml: experiment A)\n"
    "  --vehicle FILE   simulator: the vehicle (sim/config/starbug.yaml)\n"
    "  --lockstep       simulator: deterministic, as fast as the CPU allows\n"
    "  --realtime       simulator: paced against the wall clock (the default)\n"
    "  --duration S     stop after S seconds of (simulated) time; default: until SIGTERM\n"
    "  --seed N         simulator seed (noise, gusts)\n"
    "  --telemetry CSV  telemetry log (overrides telemetry.path; 'none' for no log)\n"
    "  --record DIR     record the frames, the CAN traffic (both ways) and a manifest into DIR\n"
    "  --record-every N record one frame in N (default 1: every frame)\n"
    "  --record-format F  png (lossless, compressed; the default) or raw (uncompressed PGM)\n"
    "  --replay DIR     play a recording back instead of the HAL (with its recorded config\n"
    "                   unless --config is given), at the recorded pace\n"
    "  --as-fast-as-possible  replay: lock-step, deterministic, as fast as the CPU allows\n"
    "  --insecure-files development, hal: sim only: run although a configuration file (or one\n"
    "                   it names) is writable by another user or owned by one (a warning);\n"
    "                   without it, and always with hal: linux, such a file stops the start\n"
    "  --quiet          no state-change lines\n";

}  // namespace

int parseCommandLine(const std::vector<std::string_view>& args, Options& o) {
  static constexpr std::array<cli::OptionSpec, 18> kOptions{{{"--help"},
                                                             {"--version"},
                                                             {"--config", true},
                                                             {"--record", true},
                                                             {"--replay", true},
                                                             {"--as-fast-as-possible"},
                                                             {"--record-format", true},
                                                             {"--record-every", true},
                                                             {"--insecure-files"},
                                                             {"--check-config"},
                                                             {"--telemetry", true},
                                                             {"--realtime"},
                                                             {"--world", true},
                                                             {"--vehicle", true},
                                                             {"--lockstep"},
                                                             {"--quiet"},
                                                             {"--duration", true},
                                                             {"--seed", true}}};
  bool help = false;
  bool version = false;
  auto on_option = [&](std::string_view a, const std::string& v) -> std::optional<std::string> {
    if (a == "--help") help = true;
    if (a == "--version") version = true;
    if (a == "--config") {
      o.config = v;
      o.config_given = true;
    }
    if (a == "--record") o.record_dir = v;
    if (a == "--replay") o.replay_dir = v;
    if (a == "--as-fast-as-possible") o.as_fast_as_possible = true;
    if (a == "--record-format") {
      const auto f = recording::parseFrameFormat(v);
      if (!f) return "--record-format: expected png or raw, got '" + v + "'";
      o.record_format = *f;
    }
    if (a == "--record-every") {
      const std::optional<int> n = cli::parseInt(v);
      if (!n || *n < 1 || *n > 1'000'000) {
        return "--record-every: expected an integer >= 1, got '" + v + "'";
      }
      o.record_every = *n;
    }
    if (a == "--insecure-files") o.insecure_files = true;
    if (a == "--check-config") o.check_config = true;
    if (a == "--telemetry") o.telemetry = v;
    if (a == "--realtime") o.lockstep = 0;
    if (a == "--world") o.world = v;
    if (a == "--vehicle") o.vehicle = v;
    if (a == "--lockstep") o.lockstep = 1;
    if (a == "--quiet") o.quiet = true;
    if (a == "--duration" || a == "--seed") {
      const std::optional<double> d = cli::parseNumber(v);
      if (!d || *d < 0.0) {
        return std::string(a) + ": expected a number >= 0, got '" + v + "'";
      }
      (a == "--duration" ? o.duration_s : o.seed) = *d;
    }
    return std::nullopt;
  };
  const Result<std::vector<std::string>> rest = cli::scanOptions(args, kOptions, on_option);
  if (!rest) {
    std::cerr << "auv-homing: " << rest.error().message << "\n" << kUsage;
    return 2;
  }
  if (!rest->empty()) {
    std::cerr << "auv-homing: unexpected argument '" << rest->front() << "'\n" << kUsage;
    return 2;
  }
  if (help) {
    std::cout << kUsage;
    return 0;
  }
  if (version) {
    std::cout << "auv-homing " << SSL_VERSION << "\n";
    return 0;
  }
  return -1;
}

}  // namespace ssl::auv_homing
