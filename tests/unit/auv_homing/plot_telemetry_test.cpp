// Runs scripts/plot-telemetry.py on a log written by TelemetryWriter and checks the PNGs.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "auv_homing/telemetry.hpp"
#include "io/image_io.hpp"

namespace ssl::auv_homing {
namespace {

namespace fs = std::filesystem;
using control::HomingState;

// Experiment A of the paper, in miniature: search (spinning), align, home to a 2 m stand-off,
// the target removed (lost, then search again), replaced, homed again; then docking with the
// collision sensor firing. 20 Hz, 120 s.
void writeExperiment(const std::string& path) {
  auto w = TelemetryWriter::open(path, {5, 0.0});
  ASSERT_TRUE(w.ok()) << w.error().message;
  double yaw = 0.0;
  double range = 8.0;
  for (int i = 0; i <= 2400; ++i) {
    TelemetryRecord r;
    r.t_s = 0.05 * i;
    const double t = r.t_s;
    r.state = t < 20    ? HomingState::kSearch
              : t < 25  ? HomingState::kAlign
              : t < 50  ? HomingState::kHome
              : t < 55  ? HomingState::kLost
              : t < 70  ? HomingState::kSearch
              : t < 75  ? HomingState::kAlign
              : t < 110 ? HomingState::kHome
                        : HomingState::kDocked;
    const bool seen = r.state == HomingState::kAlign || r.state == HomingState::kHome;
    if (r.state == HomingState::kSearch) yaw += 0.2 * 0.05;
    r.yaw_rad = std::remainder(yaw, 2 * std::numbers::pi);
    r.yaw_demand_rad = std::remainder(yaw + 0.05, 2 * std::numbers::pi);
    r.depth_demand_m = t < 60 ? 1.0 : 2.0;
    r.depth_m = r.depth_demand_m - 0.2 * std::exp(-std::fmod(t, 60.0) / 5.0);
    if (r.state == HomingState::kHome) range = std::max(t < 90 ? 2.0 : 0.3, range - 0.2 * 0.05);
    if (seen) {
      r.range_m = range;
      r.target_x_m = range;
      r.target_y_m = 0.2 * std::sin(t / 3.0);
      r.target_z_m = 0.05;
      r.landmarks = range < 5.0 ? 3 : 1;
      r.confidence = 0.9;
      r.latency_ms = 6.0 + 3.0 * ((i % 10) == 0);
      r.full_frame = (i % 10) == 0;
    }
    r.true_range_m = range + 0.03;
    r.true_target_x_m = range + 0.03;
    r.true_target_y_m = 0.2 * std::sin(t / 3.0) + 0.01;
    r.true_target_z_m = 0.04;
    r.collision_adc = r.state == HomingState::kDocked ? 420 : 40;
    for (std::size_t k = 0; k < 5; ++k) {
      r.thruster_cmd[k] = static_cast<float>(0.5 * std::sin(t / (2.0 + static_cast<double>(k))));
    }
    ASSERT_TRUE(w->write(r).ok());
  }
  ASSERT_TRUE(w->close().ok());
}

int run(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string script() { return std::string(SSL_SOURCE_DIR) + "/scripts/plot-telemetry.py"; }

TEST(PlotTelemetry, WritesEveryFigureAsAValidPng) {
  // Kept after the test (build/<preset>/test-output/plot-telemetry): the figures are worth a look.
  const fs::path dir = fs::path(SSL_BINARY_DIR) / "test-output" / "plot-telemetry";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string csv = (dir / "experiment-a.csv").string();
  writeExperiment(csv);
  const fs::path out = dir / "plots";
  // No skip when matplotlib is missing: install-deps.sh installs it, so its absence is a bug.
  ASSERT_EQ(run(script() + " " + csv + " " + out.string() + " --standoff 2 > " +
                (dir / "stdout.txt").string()),
            0);
  const std::vector<std::string> figures = {"overview.png",  "range.png",           "yaw.png",
                                            "depth.png",     "state.png",           "landmarks.png",
                                            "collision.png", "target_position.png", "thrusters.png",
                                            "latency.png"};
  for (const std::string& name : figures) {
    const fs::path png = out / name;
    ASSERT_TRUE(fs::exists(png)) << png;
    // libpng decodes the whole file: a truncated or corrupt PNG fails here.
    auto image = io::readImage(png.string());
    ASSERT_TRUE(image.ok()) << image.error().message;
    EXPECT_GE(image->width(), 500) << name;
    EXPECT_GE(image->height(), 300) << name;
    // Not blank: axes, text and curves are dark on the white background.
    std::int64_t dark = 0;
    for (int y = 0; y < image->height(); ++y) {
      const std::uint8_t* row = image->view().row(y);
      for (int x = 0; x < image->width(); ++x) dark += row[x] < 128 ? 1 : 0;
    }
    EXPECT_GT(dark, 2000) << name << " looks blank";
  }
}

TEST(PlotTelemetry, RefusesAFileThatIsNotATelemetryLog) {
  const fs::path dir = fs::temp_directory_path() / "ssl-plot-telemetry-bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string csv = (dir / "other.csv").string();
  {
    std::FILE* f = std::fopen(csv.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("a,b\n1,2\n", f);
    std::fclose(f);
  }
  const std::string err = (dir / "stderr.txt").string();
  EXPECT_EQ(run(script() + " " + csv + " " + (dir / "plots").string() + " 2> " + err), 2);
  std::FILE* f = std::fopen(err.c_str(), "r");
  ASSERT_NE(f, nullptr);
  char buf[512] = {};
  const std::size_t n = std::fread(buf, 1, sizeof(buf) - 1, f);
  std::fclose(f);
  const std::string message(buf, n);
  EXPECT_NE(message.find("not a telemetry log, missing columns: t_s, state"), std::string::npos)
      << message;
  EXPECT_FALSE(fs::exists(dir / "plots" / "overview.png"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ssl::auv_homing
