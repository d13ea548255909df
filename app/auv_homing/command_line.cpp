// auv-homing's command line: the usage text and the parser.
#include "command_line.hpp"

#include <cstdlib>
#include <iostream>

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
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= args.size()) {
        std::cerr << "auv-homing: " << a << " needs a value\n";
        return false;
      }
      out = std::string(args[++i]);
      return true;
    };
    std::string v;
    if (a == "--help") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--version") {
      std::cout << "auv-homing " << SSL_VERSION << "\n";
      return 0;
    } else if (a == "--config") {
      if (!value(o.config)) return 2;
      o.config_given = true;
    } else if (a == "--record") {
      if (!value(o.record_dir)) return 2;
    } else if (a == "--replay") {
      if (!value(o.replay_dir)) return 2;
    } else if (a == "--as-fast-as-possible") {
      o.as_fast_as_possible = true;
    } else if (a == "--record-format") {
      if (!value(v)) return 2;
      const auto f = recording::parseFrameFormat(v);
      if (!f) {
        std::cerr << "auv-homing: --record-format: expected png or raw, got '" << v << "'\n";
        return 2;
      }
      o.record_format = *f;
    } else if (a == "--record-every") {
      if (!value(v)) return 2;
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0' || n < 1 || n > 1'000'000) {
        std::cerr << "auv-homing: --record-every: expected an integer >= 1, got '" << v << "'\n";
        return 2;
      }
      o.record_every = static_cast<int>(n);
    } else if (a == "--insecure-files") {
      o.insecure_files = true;
    } else if (a == "--check-config") {
      o.check_config = true;
    } else if (a == "--telemetry") {
      if (!value(o.telemetry)) return 2;
    } else if (a == "--realtime") {
      o.lockstep = 0;
    } else if (a == "--world") {
      if (!value(o.world)) return 2;
    } else if (a == "--vehicle") {
      if (!value(o.vehicle)) return 2;
    } else if (a == "--lockstep") {
      o.lockstep = 1;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--duration" || a == "--seed") {
      if (!value(v)) return 2;
      char* end = nullptr;
      const double d = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(d >= 0.0)) {
        std::cerr << "auv-homing: " << a << ": expected a number >= 0, got '" << v << "'\n";
        return 2;
      }
      if (a == "--duration") {
        o.duration_s = d;
      } else {
        o.seed = d;
      }
    } else {
      std::cerr << "auv-homing: unknown argument '" << a << "'\n" << kUsage;
      return 2;
    }
  }
  return -1;
}

}  // namespace ssl::auv_homing
