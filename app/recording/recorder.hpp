// Recorder: frames and CAN traffic handed over without blocking, written to disk by its own thread.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "base/image.hpp"
#include "base/result.hpp"
#include "hal/camera.hpp"
#include "hal/can_frame.hpp"
#include "recording/recording_manifest.hpp"
#include "rt/latency_histogram.hpp"
#include "rt/spsc_ring.hpp"

namespace ssl::recording {

struct RecorderOptions {
  std::string dir;  // created if missing; must not hold a recording already
  RecordingHeader header;
  int record_every = 1;  // keep one frame in N (the rate limit); 1: every frame
  std::string can_interface = "can0";
  // A copy of this file goes into the recording (service-config.yaml); empty: none.
  std::string config_file;
};

// Counters. The producers' (frames_*, can_dropped) are exact once the producing threads
// have stopped; the writer's once finish() returned.
struct RecorderCounters {
  std::uint64_t frames_offered = 0;  // frames the camera tap saw
  std::uint64_t frames_skipped = 0;  // left out by record_every
  std::uint64_t frames_dropped = 0;  // no free buffer: the writer was behind
  std::uint64_t frames_wrong_size = 0;
  std::uint64_t frames_written = 0;
  std::uint64_t can_dropped = 0;  // CAN ring full
  std::uint64_t can_written = 0;
  std::uint64_t write_errors = 0;
};

namespace detail {
// What the taps queue for the writer (namespace scope: the rings need their noexcept default
// constructors, which a nested class does not have while its enclosing class is incomplete).
struct QueuedFrame {
  int index = -1;  // pool buffer
  std::uint32_t sequence = 0;
  std::int64_t t_capture_ns = 0;
};
struct QueuedCan {
  hal::CanFrame frame;
  char direction = 'R';
};
}  // namespace detail

// The real-time side never blocks on the disk and never allocates: every frame buffer is
// allocated in open() (kPoolFrames frames of the camera's size). The camera tap
// (offerFrame, vision thread) copies a due frame into a free buffer and queues its index in
// an SPSC ring; the CAN tap (offerCan, CAN thread) queues the frame with its direction in
// another. When no buffer is free (the writer is behind) the frame is dropped and counted,
// as a camera drops a frame nobody dequeued; likewise a full CAN ring. The writer, drain(),
// encodes each queued frame (PNG or raw), writes its file, then its manifest line (so a
// file in the manifest is complete), returns the buffer, and writes the CAN lines.
//
// drain() runs in the recorder's own thread (start()) when the service runs its threads, or
// in the loop's thread between ticks in lock-step (deterministic: nothing is dropped unless
// a tick captures more than kPoolFrames frames).
class Recorder {
 public:
  static constexpr std::size_t kPoolFrames = 8;
  static constexpr std::size_t kCanQueue = 4096;  // CAN frames between two drains
  using ErrorFn = std::function<void(const std::string&)>;

  // Creates DIR, DIR/frames, the manifest (header written) and can.log. Errors name the path.
  static Result<std::unique_ptr<Recorder>> open(const RecorderOptions& options,
                                                ErrorFn on_error = {});
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Vision thread: records `frame` if the rate limit says so and a buffer is free. A copy
  // of the frame's rows (stride removed); no allocation, no lock, no system call.
  void offerFrame(const hal::CameraFrame& frame);
  // CAN thread: records `frame` ('R' received, 'T' sent) with frame.timestamp_ns.
  void offerCan(const hal::CanFrame& frame, char direction);

  // Writer: writes everything queued and flushes. Never call it from two threads at once.
  void drain();
  // Starts the writer thread (drain() every `period_ms`).
  void start(int period_ms = 5);
  // Stops the writer thread if any, drains, writes the end line and closes the files.
  // Offers after this are dropped and counted. Returns the first write error, if any.
  Status finish(std::int64_t end_ns);

  [[nodiscard]] RecorderCounters counters() const;
  [[nodiscard]] const std::string& dir() const { return options_.dir; }
  [[nodiscard]] FrameFormat format() const { return options_.header.format; }
  // Encode + write CPU time per frame (the writer thread's), for the summary.
  [[nodiscard]] const rt::LatencyHistogram& writeTimes() const { return write_ns_; }

 private:
  using QueuedFrame = detail::QueuedFrame;
  using QueuedCan = detail::QueuedCan;

  explicit Recorder(RecorderOptions options, ErrorFn on_error);
  void fail(const std::string& message);

  RecorderOptions options_;
  ErrorFn on_error_;
  std::ofstream manifest_;
  std::ofstream can_log_;
  std::array<Image<std::uint8_t>, kPoolFrames> pool_;
  rt::SpscRing<int, 16> free_;              // writer -> vision thread
  rt::SpscRing<QueuedFrame, 16> frames_;    // vision thread -> writer
  rt::SpscRing<QueuedCan, kCanQueue> can_;  // CAN thread -> writer
  std::atomic<bool> closed_{false};
  // Producer-side counters (one writer each).
  std::uint64_t frames_offered_ = 0;
  std::atomic<std::uint64_t> frames_skipped_{0};
  std::atomic<std::uint64_t> frames_dropped_{0};
  std::atomic<std::uint64_t> frames_wrong_size_{0};
  // Writer-side.
  std::uint64_t frames_written_ = 0;
  std::uint64_t can_written_ = 0;
  std::uint64_t write_errors_ = 0;
  std::string first_error_;
  rt::LatencyHistogram write_ns_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  bool finished_ = false;
};

}  // namespace ssl::recording
