// DepthStuckMonitor and the failsafe's depth_stuck: trips on a frozen reading under a large
// one-way demand; not in still water at the set-point, nor on a slowly moving reading.
#include "control/depth_stuck_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>

#include "control/failsafe.hpp"

namespace ssl::control {
namespace {

constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kStepNs = kS / 20;  // the controller's 20 Hz

// Runs `m` at 20 Hz for `seconds` with depth(t) and demand(t); the first time (s) it reported
// stuck, or -1.
double firstStuck(DepthStuckMonitor& m, double seconds, const std::function<double(double)>& depth,
                  const std::function<double(double)>& demand) {
  for (std::int64_t now = 0; now <= static_cast<std::int64_t>(seconds * kS); now += kStepNs) {
    const double t = static_cast<double>(now) / kS;
    if (m.update(now, true, depth(t), demand(t))) return t;
  }
  return -1.0;
}

TEST(DepthStuckMonitor, AFrozenReadingUnderALargeDemandTripsAfterTheWindow) {
  DepthStuckMonitor m;  // 3 s, 2 cm, half the limit
  const double t_s = firstStuck(
      m, 10.0, [](double) { return 1.0; }, [](double) { return 0.8; });
  EXPECT_NEAR(t_s, 3.0, 1e-9);
  // Upwards too.
  DepthStuckMonitor up;
  EXPECT_NEAR(firstStuck(
                  up, 10.0, [](double) { return 1.0; }, [](double) { return -1.0; }),
              3.0, 1e-9);
}

// Sensor noise within epsilon is still "unchanged": a stuck sensor may jitter its last bits.
TEST(DepthStuckMonitor, JitterWithinEpsilonIsStillStuck) {
  DepthStuckMonitor m;
  const double t_s = firstStuck(
      m, 10.0, [](double t) { return 1.0 + 0.015 * std::sin(7.0 * t); },
      [](double) { return 0.6; });
  EXPECT_NEAR(t_s, 3.0, 1e-9);
}

// Still water at the set-point: the reading repeats exactly, the demand is small (trim).
TEST(DepthStuckMonitor, StillWaterAtTheSetPointWithASmallDemandDoesNotTrip) {
  DepthStuckMonitor m;
  EXPECT_EQ(
      firstStuck(
          m, 600.0, [](double) { return 2.0; }, [](double t) { return 0.3 + 0.1 * std::sin(t); }),
      -1.0);
}

// The vehicle moving slowly under full demand (3 cm/s: the epsilon is crossed every 0.7 s).
TEST(DepthStuckMonitor, ASlowlyChangingReadingDoesNotTrip) {
  DepthStuckMonitor m;
  EXPECT_EQ(firstStuck(
                m, 60.0, [](double t) { return 1.0 + 0.03 * t; }, [](double) { return 1.0; }),
            -1.0);
}

// A demand that swaps direction (a controller oscillating about the set-point) is not a
// consistent push; each direction restarts the window.
TEST(DepthStuckMonitor, ADemandChangingDirectionDoesNotTrip) {
  DepthStuckMonitor m;
  EXPECT_EQ(firstStuck(
                m, 60.0, [](double) { return 1.0; },
                [](double t) { return std::fmod(t, 4.0) < 2.0 ? 0.9 : -0.9; }),
            -1.0);
}

// The push must last the whole window with the reading frozen over that same window: a
// reading that froze 1 s before the push began trips 3 s after the push began.
TEST(DepthStuckMonitor, TheWindowCountsFromTheLaterOfFreezeAndPush) {
  DepthStuckMonitor m;
  const double t_s = firstStuck(
      m, 20.0, [](double t) { return t < 4.0 ? 1.0 + 0.1 * t : 1.4; },
      [](double t) { return t < 5.0 ? 0.1 : 0.9; });
  EXPECT_NEAR(t_s, 8.0, 1e-9);
}

TEST(DepthStuckMonitor, NoReadingOrANonFiniteOneRestartsTheWatch) {
  DepthStuckMonitor m;
  std::int64_t now = 0;
  for (; now < 2 * kS; now += kStepNs) ASSERT_FALSE(m.update(now, true, 1.0, 1.0));
  ASSERT_FALSE(m.update(now, false, 1.0, 1.0));  // silent: the silence failsafe's business
  now += kStepNs;
  for (; now < 4 * kS; now += kStepNs) ASSERT_FALSE(m.update(now, true, 1.0, 1.0));
  ASSERT_FALSE(m.update(now, true, std::numeric_limits<double>::quiet_NaN(), 1.0));
  for (now += kStepNs; now < 7 * kS; now += kStepNs) ASSERT_FALSE(m.update(now, true, 1.0, 1.0));
  EXPECT_TRUE(m.update(now + kS, true, 1.0, 1.0));
}

TEST(DepthStuckMonitor, AZeroWindowIsNotWatched) {
  DepthStuckMonitor m(DepthStuckConfig{0.0, 0.02, 0.5});
  EXPECT_EQ(firstStuck(
                m, 30.0, [](double) { return 1.0; }, [](double) { return 1.0; }),
            -1.0);
}

// ---- Through the failsafe ------------------------------------------------------------------

FailsafeInputs healthy(std::int64_t now, double depth_m, double demand) {
  FailsafeInputs in;
  in.kill_switch_t_ns = now;
  in.leak_t_ns = now;
  in.imu_t_ns = now;
  in.depth_t_ns = now;
  in.depth_m = depth_m;
  in.camera_t_ns = now;
  in.heave_demand_fraction = demand;
  return in;
}

TEST(FailsafeDepthStuck, TripsTheSensorActionAndLatches) {
  FailsafeConfig c;
  c.sensor_silent_action = SafeAction::kStop;
  c.latch_sensor_silence = false;  // depth_stuck latches regardless
  Failsafe f(c);
  f.start(0);
  FailsafeStatus s;
  std::int64_t now = 0;
  for (; now < 3 * kS; now += kStepNs) {
    s = f.update(now, healthy(now, 1.0, 1.0));
    ASSERT_EQ(s.action, FailsafeAction::kNone) << now;
  }
  s = f.update(now, healthy(now, 1.0, 1.0));
  EXPECT_EQ(s.action, FailsafeAction::kSafeStop);
  EXPECT_EQ(s.cause, static_cast<std::uint32_t>(kReasonDepthStuck));
  EXPECT_STREQ(reasonName(kReasonDepthStuck), "depth_stuck");
  // SAFE took the demand away; the reason stays until an operator clears it.
  for (int i = 0; i < 100; ++i) {
    now += kStepNs;
    s = f.update(now, healthy(now, 1.0, 0.0));
  }
  EXPECT_EQ(s.action, FailsafeAction::kSafeStop);
  EXPECT_NE(s.latched & kReasonDepthStuck, 0U);
  f.clearLatched();
  now += kStepNs;
  EXPECT_EQ(f.update(now, healthy(now, 1.0, 0.0)).action, FailsafeAction::kNone);
}

TEST(FailsafeDepthStuck, ASurfaceActionSurfaces) {
  FailsafeConfig c;
  c.sensor_silent_action = SafeAction::kSurface;
  c.depth_stuck_s = 1.0;
  Failsafe f(c);
  f.start(0);
  FailsafeStatus s;
  for (std::int64_t now = 0; now <= 2 * kS; now += kStepNs) s = f.update(now, healthy(now, 3, -1));
  EXPECT_EQ(s.action, FailsafeAction::kSafeSurface);
  EXPECT_EQ(s.cause, static_cast<std::uint32_t>(kReasonDepthStuck));
}

// A silent sensor is depth_silent, not depth_stuck (its last value repeats by construction).
TEST(FailsafeDepthStuck, ASilentSensorIsSilentNotStuck) {
  Failsafe f;
  f.start(0);
  FailsafeStatus s;
  for (std::int64_t now = 0; now <= 10 * kS; now += kStepNs) {
    FailsafeInputs in = healthy(now, 1.0, 1.0);
    in.depth_t_ns = 0;  // the last sample at 0
    s = f.update(now, in);
  }
  EXPECT_EQ(s.cause, static_cast<std::uint32_t>(kReasonDepthSilent));
  EXPECT_EQ(s.active & kReasonDepthStuck, 0U);
}

TEST(FailsafeDepthStuck, FieldsAreValidated) {
  FailsafeConfig c;
  c.depth_stuck_s = -1.0;
  EXPECT_EQ(validateFailsafe(c).error().message,
            "failsafe.depth_stuck_s: must be finite and >= 0, got -1");
  c = FailsafeConfig{};
  c.depth_stuck_epsilon_m = 0.0;
  EXPECT_EQ(validateFailsafe(c).error().message,
            "failsafe.depth_stuck_epsilon_m: must be finite and > 0, got 0");
  c = FailsafeConfig{};
  c.depth_stuck_min_demand = 0.0;
  EXPECT_EQ(validateFailsafe(c).error().message,
            "failsafe.depth_stuck_min_demand: must be in (0, 1] (a fraction of the heave limit), "
            "got 0");
  c.depth_stuck_min_demand = 1.0;
  EXPECT_TRUE(validateFailsafe(c).ok());
}

}  // namespace
}  // namespace ssl::control
