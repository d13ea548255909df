// The watchdog proves the whole loop: the service's real threads on the real-time simulator,
// systemd's notifications sent to a socket the test owns (NOTIFY_SOCKET). Each of vision,
// tracker, control and CAN is stalled in turn (RunOptions::starved, the runner's test hook):
// WATCHDOG=1 stops within one watchdog period and resumes once the thread runs again; READY=1
// waits until every thread has run once. Label tsan: ThreadSanitizer runs it in CI.
//
// Timing: the watchdog period is a test value, 1 s (a keep-alive every 250 ms), the budgets
// 500 ms, a stall 3 s. Asserted: no keep-alive queued between 1 s after the stall began and
// its end (the monitor notices after 500 ms plus a 10 ms sample: half a period of margin; a
// tracker's stall counts from the first observation left waiting for it); a keep-alive
// within 20 s before and after the stall; no READY=1 while a thread is held before its first
// step (not about time: a held thread cannot beat).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include "auv_homing/systemd_notify.hpp"
#include "hal/clock.hpp"
#include "hal/mock/mock_gpio.hpp"
#include "homing_service.hpp"
#include "notify_socket.hpp"
#include "service_runner.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim_io/real_time_pacer.hpp"
#include "sim_io/sim_yaml.hpp"
#include "sim_params.hpp"

namespace ssl::auv_homing {
namespace {

using std::chrono::milliseconds;

constexpr milliseconds kWatchdogPeriod{1000};
constexpr milliseconds kStall{3000};
constexpr milliseconds kPatience{20000};  // "eventually", on a loaded machine under TSan
constexpr int kNone = -1;

const char* nameOf(ServiceThread t) {
  switch (t) {
    case ServiceThread::kVision:
      return "vision";
    case ServiceThread::kTracker:
      return "tracker";
    case ServiceThread::kControl:
      return "control";
    case ServiceThread::kCan:
      return "can";
  }
  return "?";
}

int count(const std::vector<std::string>& messages, const std::string& m) {
  return static_cast<int>(std::count(messages.begin(), messages.end(), m));
}

// The simulator in real time, the service on it and runThreads in a thread of its own; the
// thread named by `held` is starved (it skips its step) while held holds its number.
class WatchdogThreads : public ::testing::TestWithParam<ServiceThread> {
 protected:
  void SetUp() override {
    ASSERT_TRUE(notify_.bound());
    auto cfg = sim_io::loadSimConfig(SSL_SOURCE_DIR "/sim/config/starbug.yaml",
                                     SSL_SOURCE_DIR "/tests/integration/worlds/facing.yaml");
    ASSERT_TRUE(cfg) << cfg.error().message;
    auto w = sim::SimWorld::create(*cfg, 5);
    ASSERT_TRUE(w) << w.error().message;
    world_.emplace(std::move(w).value());
    hal_.emplace(*world_, clock_, nodes_, [](std::int64_t ns) {
      std::this_thread::sleep_for(std::chrono::nanoseconds(ns));
    });
    ServiceParams params;
    ASSERT_TRUE(applySimVehicle(*cfg, nodes_, params));
    params.can.node.node_id = 1;
    // Sanitizers slow everything down: generous sensor timeouts keep the failsafe out of it.
    params.controller.failsafe.imu_timeout_s = 5.0;
    params.controller.failsafe.depth_timeout_s = 5.0;
    params.controller.failsafe.camera_timeout_s = 5.0;
    auto svc = HomingService::create(
        params, ServiceIo{&hal_->camera(), &hal_->canBus(), &kill_, &leak_, nullptr},
        clock_.nowNs());
    ASSERT_TRUE(svc) << svc.error().message;
    service_ = std::move(svc).value();
    sim_thread_ = std::thread([this] {
      sim_io::RealTimePacer pacer;
      pacer.start(world_->timeNs());
      while (!sim_stop_.load()) {
        hal_->advance(2'000'000);
        (void)pacer.waitUntil(world_->timeNs());
      }
    });
  }

  void TearDown() override {
    stop_.store(true);
    if (runner_.joinable()) runner_.join();
    sim_stop_.store(true);
    if (sim_thread_.joinable()) sim_thread_.join();
  }

  void start() {
    RunOptions ro;
    ro.keepalive_period_ns = 250'000'000;  // a quarter of the 1 s watchdog period
    ro.liveness.vision_ns = 500'000'000;
    ro.liveness.tracker_ns = 500'000'000;
    ro.liveness.control_ns = 500'000'000;
    ro.liveness.can_ns = 500'000'000;
    // As main.cpp does: the real notifications, to NOTIFY_SOCKET.
    ro.on_ready = [] { (void)systemd::ready(); };
    ro.on_keepalive = [this] {
      (void)systemd::watchdog();
      last_keepalive_ns_.store(clock_.nowNs());  // for the printed reaction time only
    };
    ro.starved = [this](ServiceThread t, std::int64_t /*now_ns*/) {
      return held_.load(std::memory_order_relaxed) == static_cast<int>(t);
    };
    runner_ = std::thread([this, ro] { summary_ = runThreads(*service_, clock_, ro, stop_); });
  }

  // Stops the run; the summary and the service's stats are then the runner's last word.
  void finish() {
    stop_.store(true);
    runner_.join();
  }

  test::NotifySocket notify_;
  hal::SteadyClock clock_;
  const sim::SimNodesConfig nodes_;
  std::optional<sim::SimWorld> world_;
  std::optional<sim::SimHal> hal_;
  hal::mock::MockGpioInput kill_{0, false};
  hal::mock::MockGpioInput leak_{0, false};
  std::unique_ptr<HomingService> service_;
  std::atomic<bool> sim_stop_{false};
  std::thread sim_thread_;
  std::atomic<bool> stop_{false};
  std::atomic<int> held_{kNone};
  std::atomic<std::int64_t> last_keepalive_ns_{0};
  std::thread runner_;
  RunSummary summary_;
};

// Stalled for 3 s: the keep-alive stops within one watchdog period and stays stopped while
// the thread is stalled; it resumes once the thread runs again (the monitor's verdict is
// "now", so a recovered loop is a live one: systemd restarts only a loop stalled for a whole
// WatchdogSec).
TEST_P(WatchdogThreads, AStalledThreadStopsTheKeepAliveUntilItRunsAgain) {
  const ServiceThread t = GetParam();
  start();
  ASSERT_TRUE(notify_.waitFor("READY=1", kPatience));
  ASSERT_TRUE(notify_.waitFor("WATCHDOG=1", kPatience)) << "no keep-alive before the stall";
  held_.store(static_cast<int>(t));
  if (t == ServiceThread::kTracker) {
    // A stalled tracker shows only once an observation waits for it (with no frame it has
    // nothing to do: idle, not stalled), which under ThreadSanitizer's slow vision may take a
    // while: the watchdog period counts from there.
    // Two looks 100 ms apart, the same one waiting: a step that began before the hold has
    // ended by then.
    const auto give_up = std::chrono::steady_clock::now() + kPatience;
    for (;;) {
      const HeartbeatSample a = service_->heartbeats().sample();
      std::this_thread::sleep_for(milliseconds(100));
      const HeartbeatSample b = service_->heartbeats().sample();
      if (a.observations_pushed > a.observations_consumed &&
          b.observations_consumed == a.observations_consumed) {
        break;
      }
      ASSERT_LT(std::chrono::steady_clock::now(), give_up) << "no observation reached the tracker";
    }
  }
  const auto stall_start = std::chrono::steady_clock::now();
  const std::int64_t stall_start_ns = clock_.nowNs();
  // What was sent in the first watchdog period may still be the healthy loop's: dropped.
  std::this_thread::sleep_until(stall_start + kWatchdogPeriod);
  (void)notify_.drain();
  std::this_thread::sleep_until(stall_start + kStall);
  const std::vector<std::string> during = notify_.drain();
  const double stopped_after_s =
      1e-9 * static_cast<double>(last_keepalive_ns_.load() - stall_start_ns);
  held_.store(kNone);
  EXPECT_EQ(count(during, "WATCHDOG=1"), 0)
      << nameOf(t) << " stalled, and the keep-alive went on " << count(during, "WATCHDOG=1")
      << " times after the first watchdog period";
  const auto release = std::chrono::steady_clock::now();
  EXPECT_TRUE(notify_.waitFor("WATCHDOG=1", kPatience)) << "no keep-alive after the stall";
  const double resumed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - release).count();
  finish();
  EXPECT_GE(summary_.stalls[static_cast<std::size_t>(t)], 1U) << nameOf(t);
  for (std::int16_t c : service_->thrusters().lastCommand()) EXPECT_EQ(c, 0);
  std::printf(
      "[watchdog] %s: the last keep-alive %.3f s after the stall began, the first %.3f s after "
      "it ended; %llu keep-alives\n",
      nameOf(t), stopped_after_s, resumed_s, static_cast<unsigned long long>(summary_.keepalives));
}

// Held before its first step, a thread keeps READY=1 (and every keep-alive) back; once it
// runs, READY=1 comes, before any WATCHDOG=1.
TEST_P(WatchdogThreads, ReadyWaitsUntilEveryThreadRanOnce) {
  const ServiceThread t = GetParam();
  held_.store(static_cast<int>(t));
  start();
  std::this_thread::sleep_for(kWatchdogPeriod);
  const std::vector<std::string> held = notify_.drain();
  EXPECT_TRUE(held.empty()) << nameOf(t) << " had not run, and " << held.front() << " was sent";
  held_.store(kNone);
  const std::optional<std::string> first = notify_.receive(kPatience);
  ASSERT_TRUE(first.has_value()) << "nothing sent after " << nameOf(t) << " ran";
  EXPECT_EQ(*first, "READY=1");
  EXPECT_TRUE(notify_.waitFor("WATCHDOG=1", kPatience));
  finish();
}

INSTANTIATE_TEST_SUITE_P(EachThread, WatchdogThreads,
                         ::testing::Values(ServiceThread::kVision, ServiceThread::kTracker,
                                           ServiceThread::kControl, ServiceThread::kCan),
                         [](const ::testing::TestParamInfo<ServiceThread>& p) {
                           return std::string(nameOf(p.param));
                         });

}  // namespace
}  // namespace ssl::auv_homing
