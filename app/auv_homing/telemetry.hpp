// Telemetry: one fixed-size record per controller step, and its CSV log (see plot-telemetry.py).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <limits>
#include <memory>
#include <string>
#include <type_traits>

#include "base/result.hpp"
#include "base/vehicle_limits.hpp"
#include "control/homing_controller.hpp"
#include "rt/spsc_ring.hpp"

namespace ssl::auv_homing {

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// What the controller did at one step, and what it saw: the channels of the paper's Figs. 4-6
// and what the service measures about itself. Trivially copyable and fixed size (no strings,
// no heap), so the controller thread can hand it over through an rt::SpscRing without
// allocating. NaN means "no value" (no estimate yet, no frame behind this command, not
// simulated), and the CSV says "nan".
// Frames: vehicle (body) FRD, x forward, y right, z down; yaw is the heading in NED (0 north,
// positive turning right), as control::Attitude has it.
struct TelemetryRecord {
  double t_s = 0.0;  // the controller's time of this step (s since the service started)
  control::HomingState state = control::HomingState::kSearch;
  bool full_frame = false;     // the frame behind the estimate was searched in full (else ROIs)
  std::uint8_t landmarks = 0;  // landmarks detected in that frame
  std::uint32_t failsafe_reasons = 0;  // control::FailsafeReason bits active at this step
  double yaw_rad = kNoValue;           // measured heading
  double yaw_demand_rad = kNoValue;    // the yaw controller's set-point
  double depth_m = kNoValue;           // measured depth (positive down)
  double depth_demand_m = kNoValue;
  double range_m = kNoValue;  // estimated range to the target centre
  // Estimated target centre in the vehicle frame.
  double target_x_m = kNoValue;
  double target_y_m = kNoValue;
  double target_z_m = kNoValue;
  double confidence = 0.0;  // the tracker's confidence in [0, 1]
  std::int32_t collision_adc =
      0;  // the frontal collision sensor, ADC counts (paper: 300 = contact)
  std::array<float, kMaxThrusters> thruster_cmd{};  // commands in [-1, 1], in thruster order
  double latency_ms = kNoValue;  // capture of the frame behind this command -> thruster command
  std::uint64_t deadline_misses = 0;  // control cycles started late, since the start
  // The simulator's truth (NaN on the vehicle): the target centre in the body frame, and its
  // range.
  double true_target_x_m = kNoValue;
  double true_target_y_m = kNoValue;
  double true_target_z_m = kNoValue;
  double true_range_m = kNoValue;
};
static_assert(std::is_trivially_copyable_v<TelemetryRecord>);
static_assert(std::is_nothrow_default_constructible_v<TelemetryRecord>);

// `pattern` with strftime conversions (%Y%m%d-%H%M%S...) expanded at `t` in UTC, so a service
// restarted by systemd does not overwrite the log of the run that failed. "%%" is a '%'. A
// pattern without '%' is returned as it is.
std::string expandLogPath(const std::string& pattern, std::time_t t);

// Writes TelemetryRecords as CSV: a header row naming every column with its unit (t_s, state,
// state_id, yaw_rad, yaw_demand_rad, depth_m, depth_demand_m, range_m, target_x_m, target_y_m,
// target_z_m, landmarks, confidence, collision_adc, thruster_0_cmd.., latency_ms,
// deadline_misses, failsafe_reasons, full_frame, true_target_x_m, true_target_y_m,
// true_target_z_m, true_range_m), then one row per record. Buffered (64 KiB): rows reach the
// file on flush(), close() or when the buffer fills. Not for the real-time loop: it
// formats text and writes a file; the telemetry thread drains a ring into it (drain()).
class TelemetryWriter {
 public:
  struct Options {
    int thruster_count = 8;  // thruster columns written (1..8)
    // Rows per second at most (the configuration's telemetry.rate_hz); 0: every record.
    // Time is cut in slots of 1 / rate_hz centred on its multiples, and the first record of
    // each slot is written: at the controller's own rate, jitter of the steps up to half a
    // period drops no row.
    double rate_hz = 0.0;
  };

  // Creates (truncates) the file and writes the header. Errors name the path and say why
  // ("log/t.csv: cannot open for writing: ENOENT (No such file or directory)").
  static Result<TelemetryWriter> open(const std::string& path, const Options& options);

  TelemetryWriter(TelemetryWriter&&) noexcept = default;
  TelemetryWriter& operator=(TelemetryWriter&&) noexcept = default;
  ~TelemetryWriter() = default;  // closes the file (errors then are lost: call close())

  // Appends one row (or skips it, counted, when rate_hz says it is not due). Errors name
  // the path (a full disk: "...: write failed: ENOSPC (No space left on device)").
  Status write(const TelemetryRecord& record);
  Status flush();
  // Flushes and closes; later writes fail.
  Status close();

  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::uint64_t rowsWritten() const { return rows_; }
  [[nodiscard]] std::uint64_t recordsSkipped() const { return skipped_; }

 private:
  struct FileCloser {
    void operator()(std::FILE* f) const;
  };
  TelemetryWriter(std::string path, std::unique_ptr<char[]> buffer,
                  std::unique_ptr<std::FILE, FileCloser> file, const Options& options);
  Status failure(const char* what, int error) const;

  std::string path_;
  std::unique_ptr<char[]> buffer_;  // the FILE's buffer (setvbuf): declared first, freed last
  std::unique_ptr<std::FILE, FileCloser> file_;
  Options options_;
  std::int64_t last_slot_ = 0;
  bool have_written_ = false;
  std::uint64_t rows_ = 0;
  std::uint64_t skipped_ = 0;
};

// Consumer side of the controller -> telemetry ring: pops up to `max` records into `writer`.
// Returns how many were popped, or the writer's first error (the record that failed is
// consumed). The telemetry thread calls it, then flush(), a few times a second.
template <std::size_t N>
Result<std::size_t> drain(rt::SpscRing<TelemetryRecord, N>& ring, TelemetryWriter& writer,
                          std::size_t max = N) {
  std::size_t n = 0;
  while (n < max) {
    TelemetryRecord* r = ring.front();
    if (r == nullptr) break;
    const Status s = writer.write(*r);
    ring.popFront();
    ++n;
    if (!s.ok()) return s.error();
  }
  return n;
}

}  // namespace ssl::auv_homing
