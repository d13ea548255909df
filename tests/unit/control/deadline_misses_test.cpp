// The control loop's missed deadlines: counted by the controller from its own step times,
// SAFE (deadline_misses) once max_missed_deadlines periods in a row went without a step.
#include <gtest/gtest.h>

#include <cstdint>

#include "control/failsafe.hpp"
#include "control/homing_controller.hpp"
#include "vehicle_fixture.hpp"

namespace ssl::control {
namespace {

constexpr std::int64_t kPeriodNs = 50'000'000;  // testConfig(): 20 Hz

// Every input fresh at `now`, nothing in view.
ControllerInputs fresh(std::int64_t now) {
  ControllerInputs in;
  in.now_ns = now;
  in.attitude.t_ns = now;
  in.depth_m = 1.0;
  in.depth_t_ns = now;
  in.camera_t_ns = now;
  in.kill_switch_t_ns = now;
  in.leak_t_ns = now;
  in.esc_t_ns = now;
  return in;
}

// Steps on time to 1 s, then once after a gap of `gap_periods` periods; the output of that
// step.
ControllerOutput afterGap(const ControllerConfig& c, int gap_periods) {
  Result<HomingController> made = HomingController::create(c);
  EXPECT_TRUE(made.ok());
  HomingController& h = *made;
  std::int64_t now = 0;
  for (; now <= 1'000'000'000; now += kPeriodNs) {
    EXPECT_EQ(h.step(fresh(now)).state, HomingState::kSearch) << now;
  }
  now += (gap_periods - 1) * kPeriodNs;  // the last step was one period before `now`
  return h.step(fresh(now));
}

TEST(DeadlineMisses, OnTimeAndShortGapsCarryOn) {
  const ControllerConfig c = test::testConfig();  // max_missed_deadlines 5
  for (const int gap : {1, 2, 5}) {               // a gap of 5 periods: 4 deadlines missed
    const ControllerOutput out = afterGap(c, gap);
    EXPECT_EQ(out.state, HomingState::kSearch) << gap;
    EXPECT_EQ(out.failsafe.active & kReasonDeadlineMisses, 0U) << gap;
  }
}

TEST(DeadlineMisses, NConsecutiveMissesStopAndLatch) {
  ControllerConfig c = test::testConfig();
  Result<HomingController> made = HomingController::create(c);
  ASSERT_TRUE(made.ok());
  HomingController& h = *made;
  std::int64_t now = 0;
  for (; now <= 1'000'000'000; now += kPeriodNs)
    ASSERT_EQ(h.step(fresh(now)).state, HomingState::kSearch);
  now += 5 * kPeriodNs;  // a gap of 6 periods: 5 deadlines missed
  ControllerOutput out = h.step(fresh(now));
  EXPECT_EQ(out.state, HomingState::kSafe);
  EXPECT_EQ(out.failsafe.cause, static_cast<std::uint32_t>(kReasonDeadlineMisses));
  EXPECT_EQ(out.failsafe.action, FailsafeAction::kSafeStop);
  EXPECT_EQ(out.thrusters.head(out.thruster_count).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_STREQ(reasonName(kReasonDeadlineMisses), "deadline_misses");
  // On time again: still SAFE (latch_sensor_silence, the default).
  for (int i = 0; i < 40; ++i) {
    now += kPeriodNs;
    out = h.step(fresh(now));
  }
  EXPECT_EQ(out.state, HomingState::kSafe);
  EXPECT_NE(out.failsafe.latched & kReasonDeadlineMisses, 0U);
}

TEST(DeadlineMisses, UnlatchedItClearsAtTheNextStepOnTime) {
  ControllerConfig c = test::testConfig();
  c.failsafe.latch_sensor_silence = false;
  Result<HomingController> made = HomingController::create(c);
  ASSERT_TRUE(made.ok());
  HomingController& h = *made;
  std::int64_t now = 0;
  for (; now <= 1'000'000'000; now += kPeriodNs)
    ASSERT_EQ(h.step(fresh(now)).state, HomingState::kSearch);
  now += 20 * kPeriodNs;
  EXPECT_EQ(h.step(fresh(now)).state, HomingState::kSafe);
  now += kPeriodNs;
  EXPECT_EQ(h.step(fresh(now)).state, HomingState::kSearch);  // SAFE -> SEARCH, restarting
}

TEST(DeadlineMisses, ZeroIsNotWatchedAndNegativeIsRefused) {
  ControllerConfig c = test::testConfig();
  c.failsafe.max_missed_deadlines = 0;
  EXPECT_EQ(afterGap(c, 100).failsafe.active & kReasonDeadlineMisses, 0U);
  c.failsafe.max_missed_deadlines = -1;
  EXPECT_EQ(c.validate().error().message,
            "failsafe.max_missed_deadlines: must be >= 0 (0: not watched), got -1");
}

}  // namespace
}  // namespace ssl::control
