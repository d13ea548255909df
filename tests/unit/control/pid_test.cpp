// Pid: proportional, integral, derivative-on-measurement terms, limits, anti-windup, angles.
#include "control/pid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

namespace ssl::control {
namespace {

constexpr double kDt = 0.05;

PidConfig pd(double kp, double kd) {
  PidConfig c;
  c.kp = kp;
  c.kd = kd;
  c.output_min = -100.0;
  c.output_max = 100.0;
  return c;
}

// A first-order plant x' = (u - x) / tau + disturbance, for closed-loop checks.
struct FirstOrder {
  double x = 0.0;
  double tau_s = 1.0;
  double disturbance = 0.0;
  void step(double u, double dt) { x += dt * ((u - x) / tau_s + disturbance); }
};

TEST(Pid, ProportionalOnly) {
  Pid pid(pd(2.0, 0.0));
  EXPECT_DOUBLE_EQ(pid.update(3.0, 1.0, kDt), 4.0);
  EXPECT_DOUBLE_EQ(pid.update(-1.0, 1.0, kDt), -4.0);
}

// Derivative on measurement: a setpoint step gives no derivative kick; a moving measurement
// is damped by -kd * rate.
TEST(Pid, DerivativeActsOnTheMeasurementNotTheSetpoint) {
  Pid pid(pd(1.0, 10.0));
  pid.update(0.0, 0.0, kDt);
  const double after_step = pid.update(5.0, 0.0, kDt);  // setpoint steps, measurement still
  EXPECT_DOUBLE_EQ(after_step, 5.0);                    // P only: no kick
  EXPECT_DOUBLE_EQ(pid.terms().d, 0.0);
  pid.update(5.0, 0.5, kDt);  // measurement moves at 10 /s
  EXPECT_NEAR(pid.terms().d, -100.0, 1e-9);
}

TEST(Pid, UpdateWithRateUsesTheSensorRate) {
  Pid pid(pd(0.0, 2.0));
  EXPECT_DOUBLE_EQ(pid.updateWithRate(0.0, 0.0, 3.0, kDt), -6.0);
}

// The low-pass on the derivative cuts measurement noise: an alternating +-1 mm measurement
// gives a much smaller derivative output with a 0.2 s filter than without.
TEST(Pid, DerivativeFilterAttenuatesNoise) {
  auto noise_rms = [](double filter_s) {
    PidConfig c = pd(0.0, 1.0);
    c.derivative_filter_s = filter_s;
    Pid pid(c);
    double sum2 = 0.0;
    for (int i = 0; i < 400; ++i) {
      const double out = pid.update(0.0, (i % 2 == 0) ? 0.001 : -0.001, kDt);
      if (i >= 200) sum2 += out * out;
    }
    return std::sqrt(sum2 / 200.0);
  };
  const double raw = noise_rms(0.0);
  const double filtered = noise_rms(0.2);
  EXPECT_NEAR(raw, 0.04, 1e-9);  // 2 mm per 50 ms
  EXPECT_LT(filtered, raw / 5.0);
}

// A slow ramp goes through the filter with only a lag: the filtered derivative converges to
// the true rate.
TEST(Pid, DerivativeFilterPassesASteadyRate) {
  PidConfig c = pd(0.0, 1.0);
  c.derivative_filter_s = 0.2;
  Pid pid(c);
  for (int i = 0; i < 100; ++i) pid.update(0.0, 0.3 * kDt * i, kDt);
  EXPECT_NEAR(pid.output(), -0.3, 1e-6);
}

TEST(Pid, IntegralRemovesASteadyDisturbance) {
  PidConfig c = pd(2.0, 0.0);
  c.ki = 1.0;
  Pid pid(c);
  FirstOrder plant;
  plant.disturbance = -0.5;
  for (int i = 0; i < 2000; ++i) plant.step(pid.update(1.0, plant.x, kDt), kDt);
  EXPECT_NEAR(plant.x, 1.0, 1e-4);
  // Without the integral the error stays: x = (kp - d tau) / (1 + kp) = 0.5.
  Pid p_only(pd(2.0, 0.0));
  FirstOrder plant2;
  plant2.disturbance = -0.5;
  for (int i = 0; i < 2000; ++i) plant2.step(p_only.update(1.0, plant2.x, kDt), kDt);
  EXPECT_NEAR(plant2.x, 0.5, 1e-3);
}

TEST(Pid, OutputLimitsAreRespected) {
  PidConfig c = pd(100.0, 0.0);
  c.output_min = -2.0;
  c.output_max = 3.0;
  Pid pid(c);
  EXPECT_DOUBLE_EQ(pid.update(10.0, 0.0, kDt), 3.0);
  EXPECT_TRUE(pid.limited());
  EXPECT_DOUBLE_EQ(pid.update(-10.0, 0.0, kDt), -2.0);
}

// The rate limit bounds every step of the output, both ways, and the output still gets there.
TEST(Pid, RateLimitBoundsEveryStep) {
  PidConfig c = pd(10.0, 0.0);
  c.rate_limit_per_s = 4.0;  // 0.2 per 50 ms step
  Pid pid(c);
  double prev = 0.0;
  double max_step = 0.0;
  for (int i = 0; i < 150; ++i) {
    const double sp = i < 50 ? 1.0 : -1.0;  // demands 10, then -10 (100 steps away)
    const double out = pid.update(sp, 0.0, kDt);
    max_step = std::max(max_step, std::abs(out - prev));
    prev = out;
    if (i == 49) {
      EXPECT_DOUBLE_EQ(out, 10.0);  // reached after 50 steps of 0.2
    }
  }
  EXPECT_LE(max_step, 0.2 + 1e-12);
  EXPECT_DOUBLE_EQ(prev, -10.0);
}

// Windup: a setpoint the actuator cannot reach for 20 s, then a reachable one. Without
// anti-windup the integral built up meanwhile keeps the output saturated long after the
// setpoint dropped (it must unwind first); clamping and back-calculation recover at once.
// Returns the time (s) until the plant is within 0.05 of the new setpoint for good.
double recoveryAfterSaturation(AntiWindup mode) {
  PidConfig c;
  c.kp = 2.0;
  c.ki = 1.0;
  c.output_min = -1.0;
  c.output_max = 1.0;
  c.anti_windup = mode;
  Pid pid(c);
  FirstOrder plant;
  for (int i = 0; i < 400; ++i) plant.step(pid.update(5.0, plant.x, kDt), kDt);  // saturated
  double last_outside_s = 0.0;
  for (int i = 1; i <= 6000; ++i) {
    plant.step(pid.update(0.5, plant.x, kDt), kDt);
    if (std::abs(plant.x - 0.5) >= 0.05) last_outside_s = i * kDt;
  }
  EXPECT_NEAR(plant.x, 0.5, 0.01) << static_cast<int>(mode);
  return last_outside_s;
}

TEST(Pid, AntiWindupRecoversQuicklyAfterSaturation) {
  const double none = recoveryAfterSaturation(AntiWindup::kNone);
  const double clamp = recoveryAfterSaturation(AntiWindup::kClamp);
  const double back = recoveryAfterSaturation(AntiWindup::kBackCalculation);
  std::printf(
      "[pid] recovery after 20 s of saturation: none %.2f s, clamp %.2f s, "
      "back-calculation %.2f s\n",
      none, clamp, back);
  // The PI loop alone settles in ~5 s (closed-loop pole at 0.38 /s); the wound-up integral
  // (~90 to unwind at ki * 0.5 per s) makes it several times longer.
  EXPECT_LT(clamp, 6.0);
  EXPECT_LT(back, 6.0);
  EXPECT_GT(none, 5.0 * std::max(clamp, back));
}

TEST(Pid, IntegralStaysBoundedWhileSaturated) {
  PidConfig c;
  c.kp = 1.0;
  c.ki = 5.0;
  c.output_min = -1.0;
  c.output_max = 1.0;
  for (const AntiWindup mode : {AntiWindup::kClamp, AntiWindup::kBackCalculation}) {
    c.anti_windup = mode;
    Pid pid(c);
    for (int i = 0; i < 1000; ++i) pid.update(10.0, 0.0, kDt);
    EXPECT_LE(std::abs(pid.integral()), 1.0 + 1e-9) << static_cast<int>(mode);
  }
  c.anti_windup = AntiWindup::kNone;
  Pid wound(c);
  for (int i = 0; i < 1000; ++i) wound.update(10.0, 0.0, kDt);
  EXPECT_GT(wound.integral(), 100.0);
}

TEST(Pid, IntegralLimitBoundsTheIntegralTerm) {
  PidConfig c = pd(0.0, 0.0);
  c.ki = 1.0;
  c.integral_limit = 0.5;
  c.anti_windup = AntiWindup::kNone;
  Pid pid(c);
  for (int i = 0; i < 1000; ++i) pid.update(1.0, 0.0, kDt);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.5);
}

// Outside the integral zone the integral is held (not integrated, not cleared).
TEST(Pid, IntegralZoneIntegratesOnlySmallErrors) {
  PidConfig c = pd(0.0, 0.0);
  c.ki = 1.0;
  c.integral_zone = 0.5;
  c.anti_windup = AntiWindup::kNone;
  Pid pid(c);
  for (int i = 0; i < 20; ++i) pid.update(0.4, 0.0, kDt);  // inside: 20 * 0.05 * 0.4
  EXPECT_NEAR(pid.integral(), 0.4, 1e-12);
  for (int i = 0; i < 20; ++i) pid.update(3.0, 0.0, kDt);  // outside: held
  EXPECT_NEAR(pid.integral(), 0.4, 1e-12);
  for (int i = 0; i < 20; ++i) pid.update(-0.5, 0.0, kDt);  // the edge counts as inside
  EXPECT_NEAR(pid.integral(), -0.1, 1e-12);
}

TEST(Pid, NoIntegralActionWhenKiIsZero) {
  PidConfig c = pd(1.0, 0.0);
  c.output_max = 0.5;
  c.anti_windup = AntiWindup::kBackCalculation;
  Pid pid(c);
  for (int i = 0; i < 100; ++i) pid.update(2.0, 0.0, kDt);  // saturated all the time
  EXPECT_EQ(pid.integral(), 0.0);
  EXPECT_DOUBLE_EQ(pid.update(0.0, 0.0, kDt), 0.0);
}

// Yaw: 179 degrees demanded, -179 measured: the error is -2 degrees (the short way round), not
// +358; a measurement crossing +-pi gives no derivative spike.
TEST(Pid, AnglesWrap) {
  PidConfig c = pd(1.0, 1.0);
  c.wrap_angle = true;
  Pid pid(c);
  const double deg = std::numbers::pi / 180.0;
  const double out = pid.update(179.0 * deg, -179.0 * deg, kDt);
  EXPECT_NEAR(out, -2.0 * deg, 1e-12);
  pid.update(179.0 * deg, 179.5 * deg, kDt);  // crossed +-pi: moved -1.5 degrees, not +358.5
  EXPECT_NEAR(pid.terms().d, 1.5 * deg / kDt, 1e-9);
}

TEST(Pid, NonPositiveDtOrBadInputChangesNothing) {
  PidConfig c = pd(1.0, 1.0);
  c.ki = 1.0;
  Pid pid(c);
  const double first = pid.update(1.0, 0.0, kDt);
  const double integral = pid.integral();
  EXPECT_EQ(pid.update(5.0, 0.0, 0.0), first);
  EXPECT_EQ(pid.update(5.0, 0.0, -1.0), first);
  EXPECT_EQ(pid.update(5.0, std::nan(""), kDt), first);
  EXPECT_EQ(pid.updateWithRate(5.0, 0.0, INFINITY, kDt), first);
  EXPECT_EQ(pid.integral(), integral);
}

TEST(Pid, ResetIsBumpless) {
  PidConfig c = pd(1.0, 0.0);
  c.ki = 1.0;
  c.rate_limit_per_s = 1.0;
  Pid pid(c);
  pid.reset(3.0);
  EXPECT_DOUBLE_EQ(pid.integral(), 3.0);
  // Zero error: the output continues from 3.
  EXPECT_DOUBLE_EQ(pid.update(0.0, 0.0, kDt), 3.0);
}

TEST(Pid, ValidateNamesTheField) {
  PidConfig c = pd(1.0, 0.0);
  EXPECT_TRUE(validatePid(c, "yaw_pid").ok());
  c.kp = -1.0;
  Status s = validatePid(c, "yaw_pid");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "yaw_pid.kp: must be finite and >= 0, got -1");
  c = pd(1.0, 0.0);
  c.derivative_filter_s = NAN;
  s = validatePid(c, "depth_pid");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message.rfind("depth_pid.derivative_filter_s: ", 0), 0U);
  c = pd(1.0, 0.0);
  c.output_min = 2.0;
  c.output_max = 1.0;
  s = validatePid(c, "surge_pid");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "surge_pid.output_max: must be > output_min (2), got 1");
}

}  // namespace
}  // namespace ssl::control
