// RecordingManifest: the index of a recording (camera, time base, configuration, one line a frame).
#pragma once

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/result.hpp"

namespace ssl::recording {

// A recording is a folder:
//   manifest.txt   this index (text, one record a line, '#' comments)
//   can.log        the CAN traffic, candump -l lines with a direction token: R what the
//                  service received (with the driver's timestamp), T what it sent (stamped
//                  with the service's clock when send() accepted it)
//   frames/        one file a recorded frame: 00000000.png ... (or .pgm for the raw dump)
//   service-config.yaml   a copy of the configuration file the run used, for the record
// Times are the service's clock (CLOCK_MONOTONIC on the vehicle, simulated time in the
// simulator), in ns, so frames and CAN frames share one time base.
//
// manifest.txt:
//   ssl-homing-recording 1
//   camera WIDTH HEIGHT FPS
//   frames png|raw
//   start_ns T            the service's clock when the run started
//   tick_ns N             the lock-step tick of a simulated lock-step run; 0: real time
//   config_hash HEX       FNV-1a 64 of the configuration file's bytes
//   config PATH           the configuration file (absolute; the rest of the line)
//   sim_vehicle PATH      simulator runs: the vehicle and world files
//   sim_world PATH
//   frame INDEX SEQUENCE T_CAPTURE_NS FILE    one a recorded frame, in capture order
//   end END_NS frames N skipped N dropped N can N can_dropped N write_errors N
// The header lines come before the first frame; `end` is written when the recording is
// closed (a cut-off recording has none and stays readable up to its last frame line).

inline constexpr int kManifestVersion = 1;
inline constexpr const char* kManifestFile = "manifest.txt";
inline constexpr const char* kCanLogFile = "can.log";
inline constexpr const char* kFramesDir = "frames";
inline constexpr const char* kConfigCopyFile = "service-config.yaml";

// How frames are stored: PNG (lossless; written for speed, io::writePngFast: 46 % of the raw
// size on the simulator's noisy frames for 2.9 ms of CPU) or the raw dump (the bytes as
// captured behind a 15-byte PGM P5 header, so any viewer opens it; no encoding cost).
enum class FrameFormat : std::uint8_t { kPng, kRaw };
const char* frameFormatName(FrameFormat f);       // "png", "raw"
const char* frameFormatExtension(FrameFormat f);  // ".png", ".pgm"
std::optional<FrameFormat> parseFrameFormat(std::string_view name);

struct RecordingHeader {
  int width = 0;
  int height = 0;
  double frame_rate_hz = 0.0;
  FrameFormat format = FrameFormat::kPng;
  std::int64_t start_ns = 0;
  std::int64_t tick_ns = 0;
  std::uint64_t config_hash = 0;
  std::string config_path;
  std::string sim_vehicle_path;
  std::string sim_world_path;
};

struct ManifestFrame {
  std::uint64_t index = 0;        // recorded frame number, from 0
  std::uint32_t sequence = 0;     // the camera's frame counter (gaps: frames not recorded)
  std::int64_t t_capture_ns = 0;  // the camera's capture timestamp
  std::string file;               // relative to the recording's folder
  int line = 0;                   // line of the manifest (for messages)
};

struct RecordingEnd {
  std::int64_t end_ns = 0;
  std::uint64_t frames = 0;   // frames written
  std::uint64_t skipped = 0;  // frames left out by the rate limit (--record-every)
  std::uint64_t dropped = 0;  // frames lost because the recorder was behind
  std::uint64_t can = 0;      // CAN lines written
  std::uint64_t can_dropped = 0;
  std::uint64_t write_errors = 0;
};

struct Manifest {
  std::string path;  // the manifest file, for messages
  RecordingHeader header;
  std::vector<ManifestFrame> frames;
  std::optional<RecordingEnd> end;
  // Lines that were refused and skipped ("PATH:LINE: message"); a refused frame line is a
  // frame the replay does not have.
  std::vector<std::string> errors;
};

// The header lines (with their newlines).
std::string formatHeader(const RecordingHeader& h);
// One frame line (no newline).
std::string formatFrameLine(const ManifestFrame& f);
// The end line (no newline).
std::string formatEndLine(const RecordingEnd& e);

// Parses a manifest. A bad header (first line, camera, frames, start_ns) is an error
// "NAME:LINE: message" (or "NAME: message" when a line is missing); a bad frame or end line,
// or an unknown record, is skipped and listed in Manifest::errors. Frame lines must keep
// their index increasing and their capture time non-decreasing, and name a relative file
// inside the recording (no "..").
Result<Manifest> parseManifest(std::istream& in, const std::string& name);
// Reads DIR/manifest.txt.
Result<Manifest> loadManifest(const std::string& dir);

// FNV-1a, 64 bits: a fingerprint of the configuration file, to warn when a replay runs
// with another one (not a security hash).
std::uint64_t fnv1a64(std::string_view bytes);
Result<std::uint64_t> hashFile(const std::string& path);

}  // namespace ssl::recording
