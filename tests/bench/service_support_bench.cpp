// service-support-bench: what the homing service's support pieces cost (telemetry rows, the
// configuration file, an sd_notify datagram), to place them on the right thread.
#include <benchmark/benchmark.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <string>

#include "auv_homing/systemd_notify.hpp"
#include "auv_homing/telemetry.hpp"
#include "config/service_config.hpp"

namespace {

using ssl::auv_homing::TelemetryRecord;
using ssl::auv_homing::TelemetryWriter;

TelemetryRecord record(double t_s) {
  TelemetryRecord r;
  r.t_s = t_s;
  r.state = ssl::control::HomingState::kHome;
  r.landmarks = 3;
  r.yaw_rad = 0.5;
  r.yaw_demand_rad = 0.45;
  r.depth_m = 1.52;
  r.depth_demand_m = 1.5;
  r.range_m = 2.04;
  r.target_x_m = 2.03;
  r.target_y_m = -0.12;
  r.target_z_m = 0.05;
  r.confidence = 0.93;
  r.collision_adc = 41;
  r.thruster_cmd = {0.31F, 0.29F, -0.05F, -0.04F, 0.12F, 0, 0, 0};
  r.latency_ms = 6.8;
  return r;
}

// One CSV row (format + buffered fwrite) into /dev/null: the telemetry thread's cost per
// controller step.
void BM_TelemetryRow(benchmark::State& state) {
  auto w = TelemetryWriter::open("/dev/null", {5, 0.0});
  if (!w.ok()) {
    state.SkipWithError(w.error().message.c_str());
    return;
  }
  double t = 0.0;
  for (auto _ : state) {
    if (!w->write(record(t)).ok()) state.SkipWithError("write failed");
    t += 0.05;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TelemetryRow);

// Loading the vehicle file (calibration, target, controller, every section).
void BM_LoadVehicleConfig(benchmark::State& state) {
  for (auto _ : state) {
    auto c = ssl::config::loadServiceConfig(SSL_SOURCE_DIR "/config/auv-homing-vehicle.yaml");
    if (!c.ok()) state.SkipWithError(c.error().message.c_str());
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_LoadVehicleConfig)->Unit(benchmark::kMillisecond);

// The simulator file: also loads and checks the simulator's vehicle and world files.
void BM_LoadSimConfig(benchmark::State& state) {
  for (auto _ : state) {
    auto c = ssl::config::loadServiceConfig(SSL_SOURCE_DIR "/config/auv-homing.yaml");
    if (!c.ok()) state.SkipWithError(c.error().message.c_str());
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_LoadSimConfig)->Unit(benchmark::kMillisecond);

// One WATCHDOG=1 datagram to a listening unix socket (what systemd's would be).
void BM_WatchdogPing(benchmark::State& state) {
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string name = "ssl-bench-notify-" + std::to_string(::getpid());
  std::memcpy(addr.sun_path + 1, name.data(), name.size());
  const auto len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), len) != 0) {
    state.SkipWithError("bind failed");
    return;
  }
  ::setenv("NOTIFY_SOCKET", ("@" + name).c_str(), 1);
  char buf[64];
  for (auto _ : state) {
    auto r = ssl::auv_homing::systemd::watchdog();
    if (!r.ok() || !*r) state.SkipWithError("not sent");
    benchmark::DoNotOptimize(::recv(fd, buf, sizeof(buf), MSG_DONTWAIT));
  }
  ::unsetenv("NOTIFY_SOCKET");
  ::close(fd);
}
BENCHMARK(BM_WatchdogPing)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
