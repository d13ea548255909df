// The homing service's real threads against the real-time simulator: what ThreadSanitizer
// checks in CI (label tsan). Asserts the pipeline ran end to end and stopped safely.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "hal/clock.hpp"
#include "hal/mock/mock_gpio.hpp"
#include "homing_service.hpp"
#include "service_runner.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim_io/real_time_pacer.hpp"
#include "sim_io/sim_yaml.hpp"
#include "sim_params.hpp"

namespace ssl::auv_homing {
namespace {

TEST(HomingServiceThreads, RunsEndToEndAndStopsTheThrusters) {
  auto cfg = sim_io::loadSimConfig(SSL_SOURCE_DIR "/sim/config/starbug.yaml",
                                   SSL_SOURCE_DIR "/tests/integration/worlds/facing.yaml");
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto w = sim::SimWorld::create(*cfg, 5);
  ASSERT_TRUE(w) << w.error().message;
  sim::SimWorld& world = *w;
  hal::SteadyClock clock;
  const sim::SimNodesConfig nodes;
  sim::SimHal hal(world, clock, nodes, [](std::int64_t ns) {
    std::this_thread::sleep_for(std::chrono::nanoseconds(ns));
  });
  ServiceParams params;
  ASSERT_TRUE(applySimVehicle(*cfg, nodes, params));
  params.can.node.node_id = 1;
  // Sanitizers slow everything down: generous sensor timeouts keep the failsafe out of it.
  params.controller.failsafe.imu_timeout_s = 5.0;
  params.controller.failsafe.depth_timeout_s = 5.0;
  params.controller.failsafe.camera_timeout_s = 5.0;
  // With a vision helper (as the vehicle's configuration): its bands of the detector's maps
  // are under ThreadSanitizer too.
  params.vision.helper_threads = 1;
  hal::mock::MockGpioInput kill(0, false);
  hal::mock::MockGpioInput leak(0, false);
  auto svc = HomingService::create(
      params, ServiceIo{&hal.camera(), &hal.canBus(), &kill, &leak, nullptr}, clock.nowNs());
  ASSERT_TRUE(svc) << svc.error().message;
  std::atomic<bool> sim_stop{false};
  std::thread sim_thread([&] {
    sim_io::RealTimePacer pacer;
    pacer.start(world.timeNs());
    while (!sim_stop.load()) {
      hal.advance(2'000'000);
      (void)pacer.waitUntil(world.timeNs());
    }
  });
  RunOptions ro;
  ro.duration_ns = 6'000'000'000;
  long records = 0;
  ro.on_record = [&](const ControlRecord&) { ++records; };
  std::atomic<bool> stop{false};
  const RunSummary summary = runThreads(**svc, clock, ro, stop);
  sim_stop.store(true);
  sim_thread.join();
  const ServiceStats& st = (*svc)->stats();
  EXPECT_GE(st.frames, 5U);
  EXPECT_GE(summary.control_cycles, 50U);
  EXPECT_GT(records, 50);
  EXPECT_GT((*svc)->thrusters().counters().commands_sent, 50U);
  for (std::int16_t c : (*svc)->thrusters().lastCommand()) EXPECT_EQ(c, 0);
  EXPECT_FALSE((*svc)->thrusters().armed());
  // The world starts searching (full frames), so the helper was asked; whether it got to a
  // band first depends on the machine: printed, not asserted.
  std::printf("[threads] %llu frames, %llu full; the helper did %llu coarse-pass bands\n",
              static_cast<unsigned long long>(st.frames),
              static_cast<unsigned long long>(st.full_frames),
              static_cast<unsigned long long>((*svc)->helperPool().helped()));
}

}  // namespace
}  // namespace ssl::auv_homing
