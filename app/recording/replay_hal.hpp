// ReplayHal: a recording played back behind the HAL (camera, CAN bus, clock), lock-step or paced.
#pragma once

#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "base/image.hpp"
#include "base/result.hpp"
#include "hal/camera.hpp"
#include "hal/can_bus.hpp"
#include "hal/candump_log.hpp"
#include "hal/clock.hpp"
#include "recording/recording_manifest.hpp"
#include "recording/replay_camera.hpp"
#include "recording/replay_can_bus.hpp"

namespace ssl::recording {

// The time a paced replay gives the service: the recording's start_ns until start(), then
// running at the rate of `base`, so the recorded timestamps fall due at the recorded pace.
// Held at the start while the service is set up (the detector and the particle filter take
// a while), so the first frames do not all fall due at once. start() before the threads
// that read it are started.
class PacedClock final : public hal::Clock {
 public:
  PacedClock(const hal::Clock& base, std::int64_t start_ns) : base_(base), start_ns_(start_ns) {}
  void start() {
    offset_ns_ = start_ns_ - base_.nowNs();
    started_ = true;
  }
  [[nodiscard]] std::int64_t nowNs() const override {
    return started_ ? base_.nowNs() + offset_ns_ : start_ns_;
  }

 private:
  const hal::Clock& base_;
  std::int64_t start_ns_;
  std::int64_t offset_ns_ = 0;
  bool started_ = false;
};

// Feeder-side counters (exact once the feeder has stopped).
struct ReplayCounters {
  std::uint64_t frames_delivered = 0;
  std::uint64_t frames_unreadable = 0;   // missing, truncated or undecodable file, wrong size
  std::uint64_t frames_dropped = 0;      // the service held every camera buffer
  std::uint64_t manifest_errors = 0;     // manifest lines refused (Manifest::errors)
  std::uint64_t can_delivered = 0;       // 'R' lines (and lines without a direction)
  std::uint64_t can_sends_recorded = 0;  // 'T' lines
  std::uint64_t can_bad_lines = 0;       // lines refused by the candump parser
};

// Plays a recording (see recording_manifest.hpp) back through a ReplayCamera and a
// ReplayCanBus. deliverUntil(t) hands over every frame whose capture time and every CAN
// line whose timestamp is <= t, in the recording's order (a line is never delivered before
// the ones above it). Received CAN frames keep their recorded timestamps, frames their
// sequence numbers and capture timestamps: the service sees what it saw when recording.
//
// Two ways to drive it:
//  - lock-step (Options::clock null): the replay owns a ManualClock starting at the
//    recording's start_ns; advance(dt) moves it and delivers. With runLockstep at the
//    recording's tick this reproduces a lock-step recording exactly; as fast as the CPU goes.
//  - paced (Options::clock set, e.g. a PacedClock over hal::SteadyClock): a feeder thread
//    calls deliverUntil(clock.nowNs()) every millisecond while the service runs its threads.
//
// Bad input never stops a replay: a frame file that is missing, truncated, undecodable or of
// another size is reported ("DIR/frames/00000012.png: ... (manifest.txt:19)"), dropped and
// counted; a refused manifest line is reported when opening; a bad candump line is reported
// with its file and line, skipped and counted. Frames are decoded one ahead of their time,
// so a paced replay delivers them on time.
class ReplayHal {
 public:
  using ErrorFn = std::function<void(const std::string&)>;
  struct Options {
    const hal::Clock* clock = nullptr;  // null: lock-step with the replay's own clock
    ReplayCamera::SleepFn sleep_for;    // paced: lets the camera's acquire() wait
    ErrorFn on_error;                   // each problem, as it is found (feeder thread)
  };

  // Opens DIR with its parsed manifest (loadManifest(DIR)); reports the manifest's refused
  // lines through on_error. Errors: the CAN log cannot be opened.
  static Result<std::unique_ptr<ReplayHal>> open(const std::string& dir, Manifest manifest,
                                                 Options options);

  [[nodiscard]] hal::Camera& camera() { return *camera_; }
  [[nodiscard]] hal::CanBus& canBus() { return *can_; }
  [[nodiscard]] const hal::Clock& clock() const { return *clock_; }
  [[nodiscard]] const Manifest& manifest() const { return manifest_; }
  [[nodiscard]] std::int64_t startNs() const { return manifest_.header.start_ns; }
  // The recording's end: its end line, else its last frame's capture time.
  [[nodiscard]] std::int64_t endNs() const;

  // Lock-step: moves the replay's clock by dt_ns and delivers what fell due.
  void advance(std::int64_t dt_ns);
  // Feeder: delivers everything due at t_ns.
  void deliverUntil(std::int64_t t_ns);
  // Whether every frame and CAN line has been delivered.
  [[nodiscard]] bool exhausted() const {
    return next_frame_ >= manifest_.frames.size() && !can_next_;
  }

  [[nodiscard]] const ReplayCounters& counters() const { return counters_; }
  [[nodiscard]] ReplaySendCounters sendCounters() const { return can_->sendCounters(); }

 private:
  ReplayHal(std::string dir, Manifest manifest, Options options);
  void report(const std::string& message);
  void readNextCan();
  void prepareFrame();

  std::string dir_;
  Manifest manifest_;
  Options options_;
  std::optional<hal::ManualClock> own_clock_;
  const hal::Clock* clock_ = nullptr;
  std::unique_ptr<ReplayCamera> camera_;
  std::unique_ptr<ReplayCanBus> can_;
  std::string can_path_;
  std::ifstream can_in_;
  int can_line_ = 0;
  std::optional<hal::CandumpRecord> can_next_;
  std::size_t next_frame_ = 0;
  // The next frame, decoded ahead of its time (empty when it could not be read).
  std::optional<Image<std::uint8_t>> prepared_;
  std::size_t prepared_index_ = static_cast<std::size_t>(-1);
  ReplayCounters counters_;
};

}  // namespace ssl::recording
