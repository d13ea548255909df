// Failsafe: each condition with its expected action, timeouts, latches, recovery, precedence.
#include "control/failsafe.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace ssl::control {
namespace {

constexpr std::int64_t kS = 1'000'000'000;
constexpr std::int64_t kT0 = 100 * kS;

// Every input fresh at `now`, depth 2 m, nothing wrong.
FailsafeInputs healthy(std::int64_t now) {
  FailsafeInputs in;
  in.kill_switch_t_ns = now;
  in.leak_t_ns = now;
  in.imu_t_ns = now;
  in.depth_t_ns = now;
  in.depth_m = 2.0;
  in.camera_t_ns = now;
  return in;
}

Failsafe started(const FailsafeConfig& c = {}) {
  Failsafe f(c);
  f.start(kT0);
  return f;
}

TEST(Failsafe, HealthyInputsCarryOn) {
  Failsafe f = started();
  for (int i = 0; i < 100; ++i) {
    const std::int64_t now = kT0 + i * kS / 20;
    const FailsafeStatus s = f.update(now, healthy(now));
    ASSERT_EQ(s.action, FailsafeAction::kNone);
    ASSERT_EQ(s.active, kReasonNone);
  }
}

TEST(Failsafe, KillSwitchKillsAtOnceAndLatches) {
  Failsafe f = started();
  FailsafeInputs in = healthy(kT0);
  in.kill_switch = true;
  FailsafeStatus s = f.update(kT0, in);
  EXPECT_EQ(s.action, FailsafeAction::kKill);
  EXPECT_EQ(s.cause, kReasonKillSwitch);
  // Released: still killed (latched) until an operator clears it.
  s = f.update(kT0 + kS, healthy(kT0 + kS));
  EXPECT_EQ(s.action, FailsafeAction::kKill);
  EXPECT_NE(s.latched & kReasonKillSwitch, 0U);
  f.clearLatched();
  s = f.update(kT0 + 2 * kS, healthy(kT0 + 2 * kS));
  EXPECT_EQ(s.action, FailsafeAction::kNone);
}

// The kill switch input must be read: if it goes silent we cannot know it is not pressed.
TEST(Failsafe, SilentKillSwitchKills) {
  Failsafe f = started();
  FailsafeInputs in = healthy(kT0 + 2 * kS);
  in.kill_switch_t_ns = kT0 + kS - 1;  // 1.000000001 s old, timeout 1 s
  const FailsafeStatus s = f.update(kT0 + 2 * kS, in);
  EXPECT_EQ(s.action, FailsafeAction::kKill);
  EXPECT_EQ(s.cause, kReasonKillSwitchSilent);
}

TEST(Failsafe, LeakSurfacesAndLatches) {
  Failsafe f = started();
  FailsafeInputs in = healthy(kT0);
  in.leak = true;
  EXPECT_EQ(f.update(kT0, in).action, FailsafeAction::kSafeSurface);
  const FailsafeStatus s = f.update(kT0 + kS, healthy(kT0 + kS));
  EXPECT_EQ(s.action, FailsafeAction::kSafeSurface);
  EXPECT_EQ(s.cause, kReasonLeak);
}

// Each sensor: silent for exactly its timeout is fine, a nanosecond more trips it.
TEST(Failsafe, EachSensorSilentBeyondItsTimeoutStops) {
  struct Case {
    std::int64_t FailsafeInputs::*stamp;
    double timeout_s;
    FailsafeReason reason;
  };
  const FailsafeConfig c;
  for (const Case& k :
       {Case{&FailsafeInputs::imu_t_ns, c.imu_timeout_s, kReasonImuSilent},
        Case{&FailsafeInputs::depth_t_ns, c.depth_timeout_s, kReasonDepthSilent},
        Case{&FailsafeInputs::camera_t_ns, c.camera_timeout_s, kReasonCameraSilent}}) {
    Failsafe f = started(c);
    const auto timeout_ns = static_cast<std::int64_t>(k.timeout_s * 1e9);
    const std::int64_t now = kT0 + 10 * kS;
    FailsafeInputs in = healthy(now);
    in.*k.stamp = now - timeout_ns;
    EXPECT_EQ(f.update(now, in).action, FailsafeAction::kNone) << reasonName(k.reason);
    in.*k.stamp = now - timeout_ns - 1;
    const FailsafeStatus s = f.update(now, in);
    EXPECT_EQ(s.action, FailsafeAction::kSafeStop) << reasonName(k.reason);
    EXPECT_EQ(s.cause, static_cast<std::uint32_t>(k.reason));
    // Latched by default: the sensor coming back does not clear it.
    EXPECT_EQ(f.update(now + kS, healthy(now + kS)).action, FailsafeAction::kSafeStop);
  }
}

TEST(Failsafe, SensorSilenceCanBeConfiguredToRecoverAndToSurface) {
  FailsafeConfig c;
  c.latch_sensor_silence = false;
  c.sensor_silent_action = SafeAction::kSurface;
  Failsafe f = started(c);
  const std::int64_t now = kT0 + 10 * kS;
  FailsafeInputs in = healthy(now);
  in.imu_t_ns = now - kS;
  EXPECT_EQ(f.update(now, in).action, FailsafeAction::kSafeSurface);
  EXPECT_EQ(f.update(now + kS, healthy(now + kS)).action, FailsafeAction::kNone);
}

// An input never received counts as silent from start(): a sensor that never came up trips.
TEST(Failsafe, NeverReceivedCountsFromStart) {
  Failsafe f = started();
  FailsafeInputs in = healthy(kT0);
  in.camera_t_ns = kNeverNs;
  EXPECT_EQ(f.update(kT0 + kS / 2, in).action, FailsafeAction::kNone);
  in = healthy(kT0 + 2 * kS);
  in.camera_t_ns = kNeverNs;
  EXPECT_EQ(f.update(kT0 + 2 * kS, in).cause, kReasonCameraSilent);
}

TEST(Failsafe, CanBusOffStopsAndRecoversOnceTheBusIsBackLongEnough) {
  Failsafe f = started();  // can_recovery_s = 1
  FailsafeInputs in = healthy(kT0);
  in.can_bus_off = true;
  FailsafeStatus s = f.update(kT0, in);
  EXPECT_EQ(s.action, FailsafeAction::kSafeStop);
  EXPECT_EQ(s.cause, kReasonCanBusOff);
  // Bus back: still safe for 1 s, then clear (not latched).
  std::int64_t now = kT0 + kS;
  EXPECT_EQ(f.update(now, healthy(now)).action, FailsafeAction::kSafeStop);
  now += kS / 2;
  EXPECT_EQ(f.update(now, healthy(now)).action, FailsafeAction::kSafeStop);
  now += kS / 2;
  s = f.update(now, healthy(now));
  EXPECT_EQ(s.action, FailsafeAction::kNone);
  EXPECT_EQ(s.latched, kReasonNone);
  // A flap restarts the wait.
  in = healthy(now);
  in.can_bus_off = true;
  f.update(now, in);
  now += kS / 10;
  EXPECT_EQ(f.update(now, healthy(now)).action, FailsafeAction::kSafeStop);
}

TEST(Failsafe, DepthLimitAscendsWithHysteresis) {
  FailsafeConfig c;
  c.max_depth_m = 10.0;
  c.depth_hysteresis_m = 0.5;
  Failsafe f = started(c);
  auto at = [&](double depth_m) {
    FailsafeInputs in = healthy(kT0);
    in.depth_m = depth_m;
    return f.update(kT0, in).action;
  };
  EXPECT_EQ(at(10.0), FailsafeAction::kNone);  // at the limit is allowed
  EXPECT_EQ(at(10.01), FailsafeAction::kAscend);
  EXPECT_EQ(at(9.7), FailsafeAction::kAscend);  // inside the hysteresis band
  EXPECT_EQ(at(9.49), FailsafeAction::kNone);
  EXPECT_EQ(at(9.7), FailsafeAction::kNone);  // band entered from above the limit only
}

TEST(Failsafe, MissionTimeLimitLatchesTheConfiguredAction) {
  FailsafeConfig c;
  c.mission_time_limit_s = 600.0;
  c.mission_time_action = SafeAction::kStop;
  Failsafe f = started(c);
  std::int64_t now = kT0 + 600 * kS;
  EXPECT_EQ(f.update(now, healthy(now)).action, FailsafeAction::kNone);
  now += 1;
  const FailsafeStatus s = f.update(now, healthy(now));
  EXPECT_EQ(s.action, FailsafeAction::kSafeStop);
  EXPECT_EQ(s.cause, kReasonMissionTime);
  EXPECT_NE(s.latched & kReasonMissionTime, 0U);
}

TEST(Failsafe, AbortLatchesTheAbortAction) {
  Failsafe f = started();
  f.abort();
  const FailsafeStatus s = f.update(kT0, healthy(kT0));
  EXPECT_EQ(s.action, FailsafeAction::kSafeSurface);
  EXPECT_EQ(s.cause, kReasonAbort);
}

// Precedence: kill > CAN bus-off > leak > abort > sensor silence > mission time > depth limit.
TEST(Failsafe, PrecedenceDecidesAndEveryActiveReasonIsReported) {
  Failsafe f = started();
  std::int64_t now = kT0 + 5 * kS;
  FailsafeInputs in = healthy(now);
  in.kill_switch = true;
  in.leak = true;
  in.can_bus_off = true;
  in.imu_t_ns = kT0;
  in.depth_m = 50.0;
  FailsafeStatus s = f.update(now, in);
  EXPECT_EQ(s.action, FailsafeAction::kKill);
  EXPECT_EQ(s.active, kReasonKillSwitch | kReasonLeak | kReasonCanBusOff | kReasonImuSilent |
                          kReasonDepthLimit);

  // Without the kill switch: bus-off wins over the (latched) leak...
  Failsafe g = started();
  in.kill_switch = false;
  s = g.update(now, in);
  EXPECT_EQ(s.action, FailsafeAction::kSafeStop);
  EXPECT_EQ(s.cause, kReasonCanBusOff);
  // ...and once the bus is back and recovered, the leak surfaces.
  now += 2 * kS;
  in = healthy(now);
  g.update(now, in);
  now += 2 * kS;
  s = g.update(now, healthy(now));
  EXPECT_EQ(s.action, FailsafeAction::kSafeSurface);
  EXPECT_EQ(s.cause, kReasonLeak);

  // Sensor silence beats the depth limit (ascend) and the mission time.
  FailsafeConfig c;
  c.mission_time_limit_s = 1.0;
  Failsafe h = started(c);
  now = kT0 + 5 * kS;
  in = healthy(now);
  in.depth_t_ns = now - 2 * kS;
  in.depth_m = 50.0;
  s = h.update(now, in);
  EXPECT_EQ(s.action, FailsafeAction::kSafeStop);
  EXPECT_EQ(s.cause, kReasonDepthSilent);
  EXPECT_EQ(s.active & kReasonDepthLimit, 0U);  // a stale depth does not count
}

TEST(Failsafe, UpdateArmsItselfWhenNotStarted) {
  Failsafe f;
  FailsafeInputs in;  // nothing ever received
  EXPECT_EQ(f.update(kT0, in).action, FailsafeAction::kNone);
  EXPECT_EQ(f.update(kT0 + 2 * kS, in).action, FailsafeAction::kKill);  // switch silent
}

TEST(Failsafe, SilentEscStopsOnlyWhenWatched) {
  FailsafeConfig c;
  const std::int64_t now = kT0 + 10 * kS;
  FailsafeInputs in = healthy(now);
  in.esc_t_ns = kNeverNs;  // ESCs that never report
  // Not watched by default (esc.Status is optional): carry on.
  Failsafe off = started(c);
  EXPECT_EQ(off.update(now, in).action, FailsafeAction::kNone);
  c.esc_timeout_s = 1.0;
  Failsafe f = started(c);
  in.esc_t_ns = now - kS;
  EXPECT_EQ(f.update(now, in).action, FailsafeAction::kNone);
  in.esc_t_ns = now - kS - 1;
  const FailsafeStatus s = f.update(now, in);
  EXPECT_EQ(s.action, FailsafeAction::kSafeStop);
  EXPECT_EQ(s.cause, static_cast<std::uint32_t>(kReasonEscSilent));
  EXPECT_STREQ(reasonName(kReasonEscSilent), "esc_silent");
  // Never reported at all counts from start(), like the other inputs.
  Failsafe g = started(c);
  in.esc_t_ns = kNeverNs;
  EXPECT_EQ(g.update(kT0 + kS / 2, in).action, FailsafeAction::kNone);
  EXPECT_EQ(g.update(kT0 + 2 * kS, in).cause, static_cast<std::uint32_t>(kReasonEscSilent));
}

TEST(Failsafe, ValidateNamesTheField) {
  FailsafeConfig c;
  EXPECT_TRUE(validateFailsafe(c).ok());
  c.imu_timeout_s = 0.0;
  EXPECT_EQ(validateFailsafe(c).error().message,
            "failsafe.imu_timeout_s: must be finite and > 0, got 0");
  c = FailsafeConfig{};
  c.depth_hysteresis_m = 30.0;
  EXPECT_EQ(validateFailsafe(c).error().message,
            "failsafe.depth_hysteresis_m: must be < max_depth_m (20), got 30");
  c = FailsafeConfig{};
  c.mission_time_limit_s = -1.0;
  EXPECT_EQ(validateFailsafe(c).error().message,
            "failsafe.mission_time_limit_s: must be finite and >= 0, got -1");
  c = FailsafeConfig{};
  c.esc_timeout_s = -0.5;
  EXPECT_EQ(validateFailsafe(c).error().message,
            "failsafe.esc_timeout_s: must be finite and >= 0, got -0.5");
}

}  // namespace
}  // namespace ssl::control
