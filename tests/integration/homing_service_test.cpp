// The homing service closed-loop on the simulator, lock-step: it finds the target, holds the
// stand-off, and stops the thrusters on a kill.
#include "homing_service.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <new>
#include <optional>

#include "hal/mock/mock_gpio.hpp"
#include "service_runner.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim_io/sim_yaml.hpp"
#include "sim_params.hpp"

namespace ssl::auv_homing {
namespace {

class HomingServiceSim : public ::testing::Test {
 protected:
  void build(const std::string& world_file, std::uint64_t seed = 1) {
    auto cfg = sim_io::loadSimConfig(SSL_SOURCE_DIR "/sim/config/starbug.yaml",
                                     SSL_SOURCE_DIR "/sim/config/" + world_file);
    ASSERT_TRUE(cfg) << cfg.error().message;
    sim_config_ = *cfg;
    auto w = sim::SimWorld::create(sim_config_, seed);
    ASSERT_TRUE(w) << w.error().message;
    world_ = std::make_unique<sim::SimWorld>(std::move(w).value());
    clock_ = std::make_unique<sim::SimTimeClock>(*world_);
    hal_ = std::make_unique<sim::SimHal>(*world_, *clock_, nodes_);
    ASSERT_TRUE(applySimVehicle(sim_config_, nodes_, params_));
    params_.can.node.node_id = 1;
    params_.controller.home.standoff_m = 2.0;
    io_ = ServiceIo{&hal_->camera(), &hal_->canBus(), &kill_, &leak_, nullptr, &status_led_};
    auto s = HomingService::create(params_, io_, clock_->nowNs());
    ASSERT_TRUE(s) << s.error().message;
    service_ = std::move(s).value();
  }

  // Runs the lock-step loop for `seconds`, calling `each` with every controller record.
  template <typename F>
  void run(double seconds, F&& each) {
    RunOptions ro;
    ro.control_rate_hz = 20.0;
    ro.duration_ns = static_cast<std::int64_t>(seconds * 1e9);
    ro.on_record = [&](const ControlRecord& r) { each(r); };
    std::atomic<bool> stop{false};
    runLockstep(
        *service_, *clock_, [&](std::int64_t dt) { hal_->advance(dt); }, ro, stop);
  }

  sim::SimConfig sim_config_;
  sim::SimNodesConfig nodes_;
  std::unique_ptr<sim::SimWorld> world_;
  std::unique_ptr<sim::SimTimeClock> clock_;
  std::unique_ptr<sim::SimHal> hal_;
  hal::mock::MockGpioInput kill_{0, false};
  hal::mock::MockGpioInput leak_{0, false};
  hal::mock::MockGpioOutput status_led_;
  ServiceParams params_;
  ServiceIo io_;
  std::unique_ptr<HomingService> service_;
};

TEST_F(HomingServiceSim, FindsTheTargetAndHoldsTheStandOff) {
  build("tank.yaml");
  double first_home_s = -1.0;
  int held = 0;
  int samples = 0;
  double worst = 0.0;
  int tracked_full = 0;
  int tracked_roi = 0;
  std::uint64_t misses = 0;
  // The status LED (gpio.status_led) seen at each record, by state: blinking while searching,
  // steady while homing. A record in the step after a state change may still show the old
  // state's light (the CAN thread drives it), so those are skipped.
  int search_on = 0;
  int search_off = 0;
  int home_on = 0;
  int home_off = 0;
  std::optional<control::HomingState> previous;
  run(120.0, [&](const ControlRecord& r) {
    if (previous == r.out.state) {
      const bool lit = status_led_.get();
      if (r.out.state == control::HomingState::kSearch) ++(lit ? search_on : search_off);
      if (r.out.state == control::HomingState::kHome) ++(lit ? home_on : home_off);
    }
    previous = r.out.state;
    const double t = 1e-9 * static_cast<double>(r.t_ns);
    // What the telemetry's full_frame and deadline_misses columns log.
    if (r.track_status == tracking::TrackStatus::kTracking) {
      ++(r.full_frame ? tracked_full : tracked_roi);
    }
    misses = std::max(misses, r.deadline_misses);
    if (first_home_s < 0.0 && r.out.state == control::HomingState::kHome) first_home_s = t;
    // The last 25 s: the true distance from the vehicle's origin to the target centre.
    if (t > 95.0) {
      const sim::Truth truth = world_->truth();
      const double range = truth.target_in_body_m.norm();
      ++samples;
      worst = std::max(worst, std::abs(range - 2.0));
      held += std::abs(range - 2.0) <= 0.2 ? 1 : 0;
    }
  });
  const ServiceStats& st = service_->stats();
  std::printf(
      "first HOME at %.1f s; last 25 s: within 2 +- 0.2 m in %d/%d steps (worst %.2f "
      "m off); frames %llu (full %llu, ROI %llu), with 3 landmarks %llu\n",
      first_home_s, held, samples, worst, static_cast<unsigned long long>(st.frames),
      static_cast<unsigned long long>(st.full_frames),
      static_cast<unsigned long long>(st.roi_frames),
      static_cast<unsigned long long>(st.frames_with_three));
  EXPECT_GT(first_home_s, 0.0) << "never reached HOME";
  EXPECT_GT(samples, 0);
  EXPECT_GE(held, 0.95 * samples);
  // While tracking, 9 frames in 10 are ROI frames; searching, all are full frames.
  EXPECT_GT(st.roi_frames, 0.3 * static_cast<double>(st.frames))
      << "ROI scheduling never took over";
  EXPECT_EQ(st.detect_errors, 0U);
  // The records say which estimates came from ROI frames: most while tracking, not all.
  EXPECT_GT(tracked_roi, tracked_full);
  EXPECT_GT(tracked_full, 0);
  EXPECT_EQ(misses, 0U) << "lock-step runs every control period on time";
  std::printf("status LED: SEARCH on %d / off %d records, HOME on %d / off %d\n", search_on,
              search_off, home_on, home_off);
  EXPECT_GT(search_on, 0) << "the LED blinks while searching";
  EXPECT_GT(search_off, search_on) << "the default blink is 250 ms on, 750 ms off";
  EXPECT_GT(home_on, 0);
  EXPECT_EQ(home_off, 0) << "steady while the target is held";
  EXPECT_FALSE(status_led_.get()) << "dark once the service has stopped";
}

}  // namespace
}  // namespace ssl::auv_homing
