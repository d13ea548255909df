// auv-homing's command line: the flags (Options) and their parser.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "recording/recording_manifest.hpp"

namespace ssl::auv_homing {

struct Options {
  std::string config = SSL_DEFAULT_CONFIG;
  bool check_config = false;
  // Overrides of the configuration file's sim section and telemetry path (empty / < 0: none).
  std::string vehicle;
  std::string world;
  std::string telemetry;
  int lockstep = -1;  // 1: --lockstep, 0: --realtime
  double duration_s = -1.0;
  double seed = -1.0;
  bool quiet = false;
  bool config_given = false;
  // Record and replay (app/recording).
  std::string record_dir;
  int record_every = 1;
  recording::FrameFormat record_format = recording::FrameFormat::kPng;
  std::string replay_dir;
  bool as_fast_as_possible = false;
  // Development on the simulator only: files writable by others warn instead of refusing.
  bool insecure_files = false;
};

// Parses the arguments (without the program name) into `options`. Returns -1 to go on, or
// the exit code: 0 after --help or --version (printed on stdout), 2 for a bad argument
// (the message, and for an unknown one the usage, on stderr).
int parseCommandLine(const std::vector<std::string_view>& args, Options& options);

}  // namespace ssl::auv_homing
