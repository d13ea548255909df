// TelemetryWriter: the CSV log of the controller's steps, and the log file name pattern.
#include "auv_homing/telemetry.hpp"

#include <cerrno>
#include <cmath>
#include <utility>

#include "drivers/sys_error.hpp"

namespace ssl::auv_homing {
namespace {

constexpr std::size_t kFileBuffer = std::size_t{64} * 1024;

}  // namespace

std::string expandLogPath(const std::string& pattern, std::time_t t) {
  if (pattern.find('%') == std::string::npos) return pattern;
  std::tm utc{};
  gmtime_r(&t, &utc);
  // strftime returns 0 both for "too small" and for an empty result: grow until it fits.
  for (std::size_t size = pattern.size() * 4 + 64; size <= 65536; size *= 2) {
    std::string out(size, '\0');
    // The pattern comes from the configuration: a format taken from data is the point here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
    const std::size_t n = std::strftime(out.data(), out.size(), pattern.c_str(), &utc);
#pragma GCC diagnostic pop
    if (n > 0) {
      out.resize(n);
      return out;
    }
  }
  return pattern;
}

void TelemetryWriter::FileCloser::operator()(std::FILE* f) const {
  if (f != nullptr) (void)std::fclose(f);
}

TelemetryWriter::TelemetryWriter(std::string path, std::unique_ptr<char[]> buffer,
                                 std::unique_ptr<std::FILE, FileCloser> file,
                                 const Options& options)
    : path_(std::move(path)),
      buffer_(std::move(buffer)),
      file_(std::move(file)),
      options_(options) {}

Status TelemetryWriter::failure(const char* what, int error) const {
  return Error{path_ + ": " + what + ": " + drivers::errnoText(error)};
}

Result<TelemetryWriter> TelemetryWriter::open(const std::string& path, const Options& options) {
  if (options.thruster_count < 1 || options.thruster_count > 8) {
    return Error{path + ": thruster_count must be in 1..8, got " +
                 std::to_string(options.thruster_count)};
  }
  if (!(options.rate_hz >= 0.0) || !std::isfinite(options.rate_hz)) {
    return Error{path + ": rate_hz must be >= 0 (0: every record)"};
  }
  errno = 0;
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "w"));
  if (!file) return Error{path + ": cannot open for writing: " + drivers::errnoText(errno)};
  auto buffer = std::make_unique<char[]>(kFileBuffer);
  (void)std::setvbuf(file.get(), buffer.get(), _IOFBF, kFileBuffer);
  TelemetryWriter w(path, std::move(buffer), std::move(file), options);
  std::string header =
      "t_s,state,state_id,yaw_rad,yaw_demand_rad,depth_m,depth_demand_m,range_m,target_x_m,"
      "target_y_m,target_z_m,landmarks,confidence,collision_adc";
  for (int i = 0; i < options.thruster_count; ++i) {
    header += ",thruster_" + std::to_string(i) + "_cmd";
  }
  header +=
      ",latency_ms,deadline_misses,failsafe_reasons,full_frame,true_target_x_m,"
      "true_target_y_m,true_target_z_m,true_range_m\n";
  errno = 0;
  if (std::fputs(header.c_str(), w.file_.get()) == EOF) {
    return w.failure("write failed", errno).error();
  }
  if (Status s = w.flush(); !s.ok()) return s.error();
  return w;
}

Status TelemetryWriter::write(const TelemetryRecord& r) {
  if (!file_) return Error{path_ + ": write after close"};
  if (options_.rate_hz > 0.0) {
    // One row per slot of the 1 / rate_hz grid, a record belonging to its nearest grid
    // point: at the controller's own rate every record has its own slot unless jitter
    // exceeds half a period; at a lower rate the first record of each slot is written.
    const auto slot = static_cast<std::int64_t>(std::llround(r.t_s * options_.rate_hz));
    if (have_written_ && slot <= last_slot_) {
      ++skipped_;
      return Status::okStatus();
    }
    last_slot_ = slot;
    have_written_ = true;
  }
  // One row in a stack buffer: no allocation per record. 24 numbers at most ~24 characters
  // each, plus the thrusters.
  char row[1024];
  int n = std::snprintf(
      row, sizeof(row), "%.4f,%s,%d,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%u,%.4f,%d", r.t_s,
      control::stateName(r.state), static_cast<int>(r.state), r.yaw_rad, r.yaw_demand_rad,
      r.depth_m, r.depth_demand_m, r.range_m, r.target_x_m, r.target_y_m, r.target_z_m,
      static_cast<unsigned>(r.landmarks), r.confidence, static_cast<int>(r.collision_adc));
  for (int i = 0; i < options_.thruster_count && n > 0 && n < static_cast<int>(sizeof(row)); ++i) {
    n += std::snprintf(row + n, sizeof(row) - static_cast<std::size_t>(n), ",%.4f",
                       static_cast<double>(r.thruster_cmd[static_cast<std::size_t>(i)]));
  }
  if (n > 0 && n < static_cast<int>(sizeof(row))) {
    n += std::snprintf(row + n, sizeof(row) - static_cast<std::size_t>(n),
                       ",%.3f,%llu,%lu,%d,%.4f,%.4f,%.4f,%.4f\n", r.latency_ms,
                       static_cast<unsigned long long>(r.deadline_misses),
                       static_cast<unsigned long>(r.failsafe_reasons), r.full_frame ? 1 : 0,
                       r.true_target_x_m, r.true_target_y_m, r.true_target_z_m, r.true_range_m);
  }
  if (n <= 0 || n >= static_cast<int>(sizeof(row))) {
    return Error{path_ + ": a row did not fit its buffer (a value out of range)"};
  }
  errno = 0;
  if (std::fwrite(row, 1, static_cast<std::size_t>(n), file_.get()) !=
      static_cast<std::size_t>(n)) {
    return failure("write failed", errno);
  }
  ++rows_;
  return Status::okStatus();
}

Status TelemetryWriter::flush() {
  if (!file_) return Error{path_ + ": flush after close"};
  errno = 0;
  if (std::fflush(file_.get()) != 0) return failure("write failed", errno);
  return Status::okStatus();
}

Status TelemetryWriter::close() {
  if (!file_) return Status::okStatus();
  errno = 0;
  const int rc = std::fclose(file_.release());
  if (rc != 0) return failure("close failed", errno);
  return Status::okStatus();
}

}  // namespace ssl::auv_homing
