// The live tuning table (TunableParam) and what a live change does to the running controller:
// the field named changes, nothing else; the PIDs keep their state; a new stand-off is held.
#include "control/tunable_param.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "control/pid.hpp"
#include "vehicle_fixture.hpp"

namespace ssl::control {
namespace {

TEST(TunableParam, NamesAreUniqueAndFoundBack) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kTunableCount; ++i) {
    const auto p = static_cast<TunableParam>(i);
    const TunableSpec& s = tunableSpec(p);
    EXPECT_TRUE(names.insert(std::string(s.name)).second) << s.name;
    EXPECT_EQ(findTunable(s.name), p);
    EXPECT_LE(s.name.size(), 92u - 11u) << "param.GetSet names hold 92 bytes, with controller.";
  }
  EXPECT_FALSE(findTunable("failsafe.max_depth_m").has_value());
  EXPECT_FALSE(findTunable("").has_value());
}

// Setting one parameter changes its field and no other: every other tunable reads as before.
TEST(TunableParam, EachSetsItsOwnFieldOnly) {
  const ControllerConfig base = test::testConfig();
  for (std::size_t i = 0; i < kTunableCount; ++i) {
    const auto p = static_cast<TunableParam>(i);
    ControllerConfig c = base;
    const double v = tunableValue(base, p) + 3.0;
    setTunable(c, p, v);
    EXPECT_DOUBLE_EQ(tunableValue(c, p), v) << tunableSpec(p).name;
    for (std::size_t j = 0; j < kTunableCount; ++j) {
      if (j == i) continue;
      const auto q = static_cast<TunableParam>(j);
      EXPECT_DOUBLE_EQ(tunableValue(c, q), tunableValue(base, q))
          << "setting " << tunableSpec(p).name << " changed " << tunableSpec(q).name;
    }
  }
  ControllerConfig c = base;
  setTunable(c, TunableParam::kCollisionThreshold, 411.6);
  EXPECT_EQ(c.docked.collision_threshold_adc, 412);  // an integer field, rounded
}

TEST(TunableParam, RangesBoundGainsByTheirConfiguredValue) {
  const TunableRange kp = tunableRange(TunableParam::kYawKp, 2.5);
  EXPECT_DOUBLE_EQ(kp.min, 0.0);  // a term may be switched off
  EXPECT_DOUBLE_EQ(kp.max, 10.0);
  EXPECT_DOUBLE_EQ(tunableRange(TunableParam::kYawKi, 0.0).max, 1.0);
  const TunableRange standoff = tunableRange(TunableParam::kStandoff, 2.0);
  EXPECT_GT(standoff.min, 0.0);  // never 0: that would turn a stand-off into a dock
  // A stand-off mission has the parameter; a docking one does not.
  ControllerConfig c = test::testConfig();
  c.home.standoff_m = 2.0;
  EXPECT_TRUE(tunableApplies(c, TunableParam::kStandoff));
  c.home.standoff_m = 0.0;
  EXPECT_FALSE(tunableApplies(c, TunableParam::kStandoff));
  EXPECT_FALSE(tunableSpec(TunableParam::kCollisionThreshold).safe_live);
  EXPECT_TRUE(tunableSpec(TunableParam::kYawKp).safe_live);
}

// A retune keeps the integral (in output units): doubling ki does not step the output.
TEST(PidRetune, TheOutputDoesNotJumpAndLimitsApply) {
  PidConfig c;
  c.kp = 1.0;
  c.ki = 0.5;
  c.output_min = -10.0;
  c.output_max = 10.0;
  Pid pid(c);
  double out = 0.0;
  for (int i = 0; i < 200; ++i) out = pid.update(1.0, 0.0, 0.05);  // a steady error of 1
  const double integral = pid.integral();
  ASSERT_GT(integral, 2.0);
  c.ki = 1.0;
  pid.retune(c);
  const double next = pid.update(1.0, 0.0, 0.05);
  // At most one step's integration apart; rescaling the integral by the new ki would have
  // stepped the output by the whole integral (> 2).
  EXPECT_NEAR(next, out, 0.05 + 1e-9);
  c.output_max = 2.0;
  pid.retune(c);
  EXPECT_LE(pid.integral(), 2.0);
  c.ki = 0.0;
  pid.retune(c);
  EXPECT_EQ(pid.integral(), 0.0);
}

// In closed loop on the test plant: holding 2 m, the stand-off is changed live to 3 m and the
// vehicle settles there, in HOME throughout.
TEST(HomingClosedLoop, ALiveStandoffChangeIsHeld) {
  test::Sim sim(test::testConfig());
  const double heading = sim.plant.yaw_rad;
  sim.world.target_m = {sim.plant.north_m + 5.0 * std::cos(heading),
                        sim.plant.east_m + 5.0 * std::sin(heading), sim.plant.depth_m};
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 30.0));
  sim.run(40.0);
  EXPECT_NEAR(sim.history.back().range_m, 2.0, 0.2);
  sim.controller().setTunable(TunableParam::kStandoff, 3.0);
  sim.run(40.0);
  double worst = 0.0;
  for (std::size_t i = sim.history.size() - 200; i < sim.history.size(); ++i) {
    worst = std::max(worst, std::abs(sim.history[i].range_m - 3.0));
    ASSERT_EQ(sim.history[i].state, HomingState::kHome);
  }
  EXPECT_LE(worst, 0.2);
  EXPECT_DOUBLE_EQ(sim.controller().config().home.standoff_m, 3.0);
}

}  // namespace
}  // namespace ssl::control
