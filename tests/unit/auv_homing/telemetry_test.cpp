// Tests of the telemetry CSV: header, values, NaN, decimation, the ring drain, errors, file names.
#include "auv_homing/telemetry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace ssl::auv_homing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::vector<std::vector<std::string>> readCsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(split(line));
  return rows;
}

std::string tempFile(const std::string& name) {
  return (fs::temp_directory_path() / ("ssl-telemetry-" + name)).string();
}

// The column of `name` in `header`, -1 if absent.
int column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

TelemetryRecord sample(double t_s) {
  TelemetryRecord r;
  r.t_s = t_s;
  r.state = control::HomingState::kHome;
  r.full_frame = true;
  r.landmarks = 3;
  r.failsafe_reasons = control::kReasonLeak | control::kReasonImuSilent;
  r.yaw_rad = 0.5;
  r.yaw_demand_rad = -0.25;
  r.depth_m = 1.5;
  r.depth_demand_m = 2.0;
  r.range_m = 2.125;
  r.target_x_m = 2.1;
  r.target_y_m = -0.3;
  r.target_z_m = 0.05;
  r.confidence = 0.875;
  r.collision_adc = 312;
  r.thruster_cmd = {0.5F, -0.25F, 1.0F, -1.0F, 0.125F, 0.0F, 0.0F, 0.0F};
  r.latency_ms = 7.25;
  r.deadline_misses = 4;
  return r;
}

TEST(Telemetry, HeaderNamesEveryColumnWithItsUnit) {
  const std::string path = tempFile("header.csv");
  auto w = TelemetryWriter::open(path, {5, 0.0});
  ASSERT_TRUE(w.ok()) << w.error().message;
  ASSERT_TRUE(w->close().ok());
  const auto rows = readCsv(path);
  ASSERT_EQ(rows.size(), 1U);
  const std::vector<std::string> want = {"t_s",
                                         "state",
                                         "state_id",
                                         "yaw_rad",
                                         "yaw_demand_rad",
                                         "depth_m",
                                         "depth_demand_m",
                                         "range_m",
                                         "target_x_m",
                                         "target_y_m",
                                         "target_z_m",
                                         "landmarks",
                                         "confidence",
                                         "collision_adc",
                                         "thruster_0_cmd",
                                         "thruster_1_cmd",
                                         "thruster_2_cmd",
                                         "thruster_3_cmd",
                                         "thruster_4_cmd",
                                         "latency_ms",
                                         "deadline_misses",
                                         "failsafe_reasons",
                                         "full_frame",
                                         "true_target_x_m",
                                         "true_target_y_m",
                                         "true_target_z_m",
                                         "true_range_m"};
  EXPECT_EQ(rows[0], want);
  fs::remove(path);
}

TEST(Telemetry, RowsHoldTheRecordsValues) {
  const std::string path = tempFile("values.csv");
  auto w = TelemetryWriter::open(path, {5, 0.0});
  ASSERT_TRUE(w.ok()) << w.error().message;
  TelemetryRecord sim = sample(1.25);
  sim.true_target_x_m = 2.0;
  sim.true_target_y_m = -0.25;
  sim.true_target_z_m = 0.0;
  sim.true_range_m = 2.0156;
  ASSERT_TRUE(w->write(sample(0.05)).ok());
  ASSERT_TRUE(w->write(sim).ok());
  ASSERT_TRUE(w->write(TelemetryRecord{}).ok());
  EXPECT_EQ(w->rowsWritten(), 3U);
  ASSERT_TRUE(w->close().ok());
  const auto rows = readCsv(path);
  ASSERT_EQ(rows.size(), 4U);
  const auto& h = rows[0];
  for (std::size_t i = 1; i < rows.size(); ++i) ASSERT_EQ(rows[i].size(), h.size()) << i;
  const auto at = [&](std::size_t row, const char* name) {
    const int c = column(h, name);
    EXPECT_GE(c, 0) << name;
    return c < 0 ? std::string() : rows[row][static_cast<std::size_t>(c)];
  };
  EXPECT_EQ(at(1, "t_s"), "0.0500");
  EXPECT_EQ(at(1, "state"), "HOME");
  EXPECT_EQ(at(1, "state_id"), "2");
  EXPECT_DOUBLE_EQ(std::stod(at(1, "yaw_rad")), 0.5);
  EXPECT_DOUBLE_EQ(std::stod(at(1, "yaw_demand_rad")), -0.25);
  EXPECT_DOUBLE_EQ(std::stod(at(1, "depth_demand_m")), 2.0);
  EXPECT_NEAR(std::stod(at(1, "range_m")), 2.125, 1e-4);
  EXPECT_NEAR(std::stod(at(1, "target_y_m")), -0.3, 1e-4);
  EXPECT_EQ(at(1, "landmarks"), "3");
  EXPECT_NEAR(std::stod(at(1, "confidence")), 0.875, 1e-4);
  EXPECT_EQ(at(1, "collision_adc"), "312");
  EXPECT_DOUBLE_EQ(std::stod(at(1, "thruster_1_cmd")), -0.25);
  EXPECT_DOUBLE_EQ(std::stod(at(1, "thruster_4_cmd")), 0.125);
  EXPECT_EQ(column(h, "thruster_5_cmd"), -1);  // five thrusters: five columns
  EXPECT_DOUBLE_EQ(std::stod(at(1, "latency_ms")), 7.25);
  EXPECT_EQ(at(1, "deadline_misses"), "4");
  EXPECT_EQ(std::stoul(at(1, "failsafe_reasons")),
            static_cast<unsigned long>(control::kReasonLeak | control::kReasonImuSilent));
  EXPECT_EQ(at(1, "full_frame"), "1");
  // Not simulated: no truth.
  EXPECT_EQ(at(1, "true_range_m"), "nan");
  EXPECT_EQ(at(1, "true_target_x_m"), "nan");
  // Simulated: the truth is there.
  EXPECT_NEAR(std::stod(at(2, "true_range_m")), 2.0156, 1e-4);
  EXPECT_NEAR(std::stod(at(2, "true_target_y_m")), -0.25, 1e-4);
  // A default record: no estimate, no latency.
  EXPECT_EQ(at(3, "range_m"), "nan");
  EXPECT_EQ(at(3, "latency_ms"), "nan");
  EXPECT_EQ(at(3, "state"), "SEARCH");
  fs::remove(path);
}

// Rows written out of `count` records at 20 Hz with +-10 ms of jitter, at `rate_hz`.
std::uint64_t rowsAt(double rate_hz, int count) {
  const std::string path = tempFile("rate.csv");
  auto w = TelemetryWriter::open(path, {4, rate_hz});
  EXPECT_TRUE(w.ok());
  for (int i = 0; i < count; ++i) {
    const double jitter_s = (i % 3 == 0 ? 0.010 : (i % 3 == 1 ? -0.010 : 0.0));
    EXPECT_TRUE(w->write(sample(0.05 * i + jitter_s)).ok());
  }
  EXPECT_EQ(w->rowsWritten() + w->recordsSkipped(), static_cast<std::uint64_t>(count));
  const std::uint64_t rows = w->rowsWritten();
  fs::remove(path);
  return rows;
}

TEST(Telemetry, RateHzDecimatesWithoutLosingRowsToJitter) {
  EXPECT_EQ(rowsAt(0.0, 200), 200U);   // every record
  EXPECT_EQ(rowsAt(20.0, 200), 200U);  // the controller's rate: jitter costs no row
  // Records span 0.01..9.94 s: the slots of multiples 0..50 of 0.2 s, and 0..10 of 1 s.
  EXPECT_EQ(rowsAt(5.0, 200), 51U);
  EXPECT_EQ(rowsAt(1.0, 200), 11U);
}

TEST(Telemetry, DrainEmptiesTheRingIntoTheFile) {
  const std::string path = tempFile("drain.csv");
  auto w = TelemetryWriter::open(path, {8, 0.0});
  ASSERT_TRUE(w.ok());
  rt::SpscRing<TelemetryRecord, 16> ring;
  for (int i = 0; i < 12; ++i) ASSERT_TRUE(ring.tryPush(sample(0.05 * i)));
  auto n = drain(ring, *w, 5);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 5U);
  n = drain(ring, *w);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 7U);
  n = drain(ring, *w);
  ASSERT_TRUE(n.ok());
  EXPECT_EQ(*n, 0U);
  ASSERT_TRUE(w->close().ok());
  const auto rows = readCsv(path);
  ASSERT_EQ(rows.size(), 13U);
  EXPECT_EQ(rows[12][0], "0.5500");  // in order
  fs::remove(path);
}

TEST(Telemetry, ErrorsNameThePathAndTheReason) {
  const std::string missing = "/nonexistent-dir/telemetry.csv";
  auto w = TelemetryWriter::open(missing, {});
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().message,
            missing + ": cannot open for writing: ENOENT (No such file or directory)");

  auto bad = TelemetryWriter::open(tempFile("bad.csv"), {9, 0.0});
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("thruster_count must be in 1..8, got 9"), std::string::npos);

  // /dev/full takes the open and refuses every write: the error surfaces at the latest on
  // flush (the rows are buffered).
  auto full = TelemetryWriter::open("/dev/full", {});
  if (full.ok()) {
    Status s = Status::okStatus();
    for (int i = 0; i < 2000 && s.ok(); ++i) s = full->write(sample(i));
    if (s.ok()) s = full->flush();
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().message, "/dev/full: write failed: ENOSPC (No space left on device)");
  } else {
    EXPECT_EQ(full.error().message, "/dev/full: write failed: ENOSPC (No space left on device)");
  }

  auto closed = TelemetryWriter::open(tempFile("closed.csv"), {});
  ASSERT_TRUE(closed.ok());
  ASSERT_TRUE(closed->close().ok());
  const Status after = closed->write(sample(0));
  ASSERT_FALSE(after.ok());
  EXPECT_NE(after.error().message.find("write after close"), std::string::npos);
  fs::remove(tempFile("closed.csv"));
}

TEST(Telemetry, LogPathPatternsExpandInUtc) {
  EXPECT_EQ(expandLogPath("/var/log/auv-homing/telemetry-%Y%m%d-%H%M%S.csv", 86400 + 3661),
            "/var/log/auv-homing/telemetry-19700102-010101.csv");
  EXPECT_EQ(expandLogPath("plain.csv", 0), "plain.csv");
  EXPECT_EQ(expandLogPath("100%%.csv", 0), "100%.csv");
}

}  // namespace
}  // namespace ssl::auv_homing
