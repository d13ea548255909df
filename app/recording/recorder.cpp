// Recorder: the taps' lock-free handoff and the writer that encodes frames and writes the logs.
#include "recording/recorder.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <span>
#include <system_error>

#include "hal/candump_log.hpp"
#include "io/image_io.hpp"

namespace ssl::recording {
namespace {

// CPU time of the calling thread: what encoding costs, whatever else the machine runs.
std::int64_t threadCpuNs() {
  timespec t{};
  (void)clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<std::int64_t>(t.tv_sec) * 1'000'000'000 + t.tv_nsec;
}

}  // namespace

Recorder::Recorder(RecorderOptions options, ErrorFn on_error)
    : options_(std::move(options)), on_error_(std::move(on_error)) {}

Result<std::unique_ptr<Recorder>> Recorder::open(const RecorderOptions& options, ErrorFn on_error) {
  namespace fs = std::filesystem;
  const RecordingHeader& h = options.header;
  if (options.dir.empty()) return Error{"record: no folder given"};
  if (h.width <= 0 || h.height <= 0) return Error{"record: the camera has no size"};
  if (options.record_every < 1) {
    return Error{"record: --record-every must be >= 1, got " +
                 std::to_string(options.record_every)};
  }
  std::error_code ec;
  fs::create_directories(fs::path(options.dir) / kFramesDir, ec);
  if (ec) return Error{options.dir + ": cannot create (" + ec.message() + ")"};
  const std::string manifest_path = options.dir + "/" + kManifestFile;
  if (fs::exists(manifest_path, ec)) {
    return Error{manifest_path + ": a recording is already there (record into a new folder)"};
  }
  std::unique_ptr<Recorder> r(new Recorder(options, std::move(on_error)));
  r->manifest_.open(manifest_path, std::ios::out | std::ios::trunc);
  if (!r->manifest_) return Error{manifest_path + ": cannot create"};
  const std::string can_path = options.dir + "/" + kCanLogFile;
  r->can_log_.open(can_path, std::ios::out | std::ios::trunc);
  if (!r->can_log_) return Error{can_path + ": cannot create"};
  if (!options.config_file.empty()) {
    fs::copy_file(options.config_file, fs::path(options.dir) / kConfigCopyFile,
                  fs::copy_options::overwrite_existing, ec);
    if (ec)
      return Error{options.config_file + ": cannot copy into the recording (" + ec.message() + ")"};
  }
  r->manifest_ << formatHeader(h);
  r->manifest_.flush();
  if (!r->manifest_) return Error{manifest_path + ": write error"};
  for (std::size_t i = 0; i < kPoolFrames; ++i) {
    r->pool_[i].reset(h.width, h.height);
    (void)r->free_.tryPush(static_cast<int>(i));
  }
  return r;
}

Recorder::~Recorder() {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void Recorder::offerFrame(const hal::CameraFrame& frame) {
  const std::uint64_t n = frames_offered_++;
  if (n % static_cast<std::uint64_t>(options_.record_every) != 0) {
    frames_skipped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (closed_.load(std::memory_order_relaxed)) {
    frames_dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  if (frame.image.width != options_.header.width || frame.image.height != options_.header.height) {
    frames_wrong_size_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  int index = -1;
  if (!free_.tryPop(&index)) {
    frames_dropped_.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  Image<std::uint8_t>& buf = pool_[static_cast<std::size_t>(index)];
  for (int y = 0; y < frame.image.height; ++y) {
    std::copy_n(frame.image.row(y), frame.image.width, buf.view().row(y));
  }
  // Room for every buffer of the pool: never fails.
  (void)frames_.tryPush(QueuedFrame{index, frame.sequence, frame.t_capture_ns});
}

void Recorder::offerCan(const hal::CanFrame& frame, char direction) {
  if (closed_.load(std::memory_order_relaxed)) return;
  // A full ring counts the drop itself (can_.dropped()).
  (void)can_.tryPushWith([&](QueuedCan& slot) {
    slot.frame = frame;
    slot.direction = direction;
  });
}

void Recorder::fail(const std::string& message) {
  ++write_errors_;
  if (first_error_.empty()) first_error_ = message;
  // The first few only: a full disk would otherwise print one line a frame.
  if (write_errors_ <= 5 && on_error_) on_error_(message);
}

void Recorder::drain() {
  QueuedFrame q;
  while (frames_.tryPop(&q)) {
    const std::int64_t t0 = threadCpuNs();
    const Image<std::uint8_t>& buf = pool_[static_cast<std::size_t>(q.index)];
    char name[32];
    std::snprintf(name, sizeof name, "%08llu%s", static_cast<unsigned long long>(frames_written_),
                  frameFormatExtension(options_.header.format));
    const std::string rel = std::string(kFramesDir) + "/" + name;
    const std::string path = options_.dir + "/" + rel;
    const Status s = options_.header.format == FrameFormat::kPng
                         ? io::writePngFast(path, buf.view())
                         : io::writePgm(path, buf.view());
    (void)free_.tryPush(q.index);  // never fails: the ring holds every index
    if (!s) {
      fail("record: " + s.error().message);
      continue;
    }
    ManifestFrame f;
    f.index = frames_written_++;
    f.sequence = q.sequence;
    f.t_capture_ns = q.t_capture_ns;
    f.file = rel;
    manifest_ << formatFrameLine(f) << '\n';
    write_ns_.record(threadCpuNs() - t0);
  }
  QueuedCan c;
  std::array<char, hal::kCandumpMaxLine + 3> line{};
  while (can_.tryPop(&c)) {
    std::size_t n = hal::formatCandump(c.frame, options_.can_interface,
                                       std::span<char>(line.data(), hal::kCandumpMaxLine));
    if (n == 0) {
      fail("record: CAN interface name \"" + options_.can_interface + "\" is not 1..15 characters");
      continue;
    }
    line[n++] = ' ';
    line[n++] = c.direction;
    line[n++] = '\n';
    can_log_.write(line.data(), static_cast<std::streamsize>(n));
    ++can_written_;
  }
  manifest_.flush();
  can_log_.flush();
  if (!manifest_ || !can_log_) {
    fail("record: " + options_.dir + ": write error on the manifest or the CAN log");
    manifest_.clear();
    can_log_.clear();
  }
}

void Recorder::start(int period_ms) {
  if (thread_.joinable()) return;
  stop_.store(false);
  thread_ = std::thread([this, period_ms] {
    while (!stop_.load(std::memory_order_relaxed)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(period_ms));
    }
  });
}

Status Recorder::finish(std::int64_t end_ns) {
  if (finished_) return first_error_.empty() ? Status{} : Status{Error{first_error_}};
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  drain();
  closed_.store(true);
  const RecorderCounters c = counters();
  RecordingEnd e;
  e.end_ns = end_ns;
  e.frames = c.frames_written;
  e.skipped = c.frames_skipped;
  e.dropped = c.frames_dropped + c.frames_wrong_size;
  e.can = c.can_written;
  e.can_dropped = c.can_dropped;
  e.write_errors = c.write_errors;
  manifest_ << formatEndLine(e) << '\n';
  manifest_.close();
  can_log_.close();
  if (!manifest_ || !can_log_) fail("record: " + options_.dir + ": error closing the files");
  finished_ = true;
  return first_error_.empty() ? Status{} : Status{Error{first_error_}};
}

RecorderCounters Recorder::counters() const {
  RecorderCounters c;
  c.frames_offered = frames_offered_;
  c.frames_skipped = frames_skipped_.load(std::memory_order_relaxed);
  c.frames_dropped = frames_dropped_.load(std::memory_order_relaxed);
  c.frames_wrong_size = frames_wrong_size_.load(std::memory_order_relaxed);
  c.frames_written = frames_written_;
  c.can_dropped = can_.dropped();
  c.can_written = can_written_;
  c.write_errors = write_errors_;
  return c;
}

}  // namespace ssl::recording
