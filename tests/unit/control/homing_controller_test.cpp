// HomingController: each state transition and each failsafe with its expected outcome, then
// closed-loop scenarios on the test plant (the paper's experiments A and C, with a current).
#include "control/homing_controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "control/angle.hpp"
#include "vehicle_fixture.hpp"

namespace ssl::control {
namespace {

using test::kPi;
using test::Sim;
using test::testConfig;

constexpr double kDeg = kPi / 180.0;

// Puts the target at `bearing_rad` and `range_m` from the plant's current pose, at the
// plant's depth.
void placeTarget(Sim& sim, double bearing_rad, double range_m) {
  const double heading = sim.plant.yaw_rad + bearing_rad;
  sim.world.target_m = {sim.plant.north_m + range_m * std::cos(heading),
                        sim.plant.east_m + range_m * std::sin(heading), sim.plant.depth_m};
}

bool allZero(const ControllerOutput& out) { return out.thrusters.isZero(0.0); }

// ---- Configuration --------------------------------------------------------------------------

TEST(ControllerConfig, DefaultsWithAnAllocationAreValid) {
  EXPECT_TRUE(testConfig().validate().ok()) << testConfig().validate().error().message;
  // Without an allocation matrix the configuration is refused.
  EXPECT_EQ(ControllerConfig{}.validate().error().message,
            "allocation.thruster_count: must be in 1..8, got 0");
}

TEST(ControllerConfig, ValidateNamesTheField) {
  ControllerConfig c = testConfig();
  c.search.depths_m = {1.0, 2.0, 12.0};
  EXPECT_EQ(c.validate().error().message,
            "search.depths_m[2]: must be within 0.3..10 (depth.min_depth_m..depth.max_depth_m), "
            "got 12");
  c = testConfig();
  c.search.depths_m.clear();
  EXPECT_EQ(c.validate().error().message, "search.depths_m: must list at least one depth");
  c = testConfig();
  c.yaw_pid.wrap_angle = false;
  EXPECT_EQ(c.validate().error().message, "yaw_pid.wrap_angle: must be true (yaw is an angle)");
  c = testConfig();
  c.surge_pid.kd = -1.0;
  EXPECT_EQ(c.validate().error().message, "surge_pid.kd: must be finite and >= 0, got -1");
  c = testConfig();
  c.depth.max_depth_m = 25.0;
  EXPECT_EQ(c.validate().error().message,
            "depth.max_depth_m: must be <= failsafe.max_depth_m (20), got 25");
  c = testConfig();
  c.target.min_confidence = 1.5;
  EXPECT_EQ(c.validate().error().message, "target.min_confidence: must be within 0..1, got 1.5");
  c = testConfig();
  c.home.axis_sigma_rad = 2.0;
  EXPECT_EQ(c.validate().error().message, "home.axis_sigma_rad: must be within 0..pi/2, got 2");
  c = testConfig();
  c.failsafe.camera_timeout_s = -2.0;
  EXPECT_EQ(c.validate().error().message,
            "failsafe.camera_timeout_s: must be finite and > 0, got -2");
  // Thrusters that cannot yaw (only the two vertical ones and one pushing forward).
  c = testConfig();
  c.allocation.thruster_count = 3;
  c.allocation.matrix.col(0) = c.allocation.matrix.col(4);
  c.allocation.matrix.col(1) = c.allocation.matrix.col(5);
  c.allocation.matrix.col(2) << 25, 0, 0, 0, 0, 0;
  EXPECT_EQ(c.validate().error().message,
            "allocation.matrix: the thrusters cannot command yaw on its own (homing needs surge, "
            "heave and yaw)");
  EXPECT_FALSE(HomingController::create(c).ok());
}

// ---- SEARCH ---------------------------------------------------------------------------------

// Nothing in view: the vehicle spins at the search rate (after the start transient).
TEST(HomingController, SearchSpinsAtTheConfiguredRate) {
  Sim sim(testConfig());
  sim.world.target_present = false;
  sim.run(20.0);
  const double r = sim.plant.r;
  EXPECT_NEAR(r, 0.2, 0.01);
  EXPECT_EQ(sim.history.back().state, HomingState::kSearch);
  EXPECT_DOUBLE_EQ(sim.history.back().out.wrench[kSurge], 0.0);
}

// A target 14 m away, beyond the camera's 8 m: spinning in place never finds it; the
// expanding square (legs of 20 s at 10 N, 5 m per leg unit on the test plant) does, and homes
// on it. The first leg starts after one full turn, on the heading where the spin ended, and
// drives (surge > 0) on it.
TEST(HomingController, ExpandingSquareFindsATargetBeyondTheSpinsReach) {
  for (const SearchPattern pattern : {SearchPattern::kSpin, SearchPattern::kExpandingSquare}) {
    ControllerConfig c = testConfig();
    c.search.depths_m = {1.0};
    c.search.pattern = pattern;
    c.search.leg_s = 20.0;
    c.search.transit_surge_n = 10.0;
    Sim sim(c);
    sim.world.target_m = {14.0, 0.0, 1.0};
    const bool found = sim.runUntil(HomingState::kAlign, 600.0);
    double farthest = 0.0;
    double first_leg_yaw = 0.0;
    bool first_leg = false;
    for (const auto& r : sim.history) {
      if (!first_leg && r.out.wrench[kSurge] > 0.0) {
        first_leg = true;
        first_leg_yaw = r.out.yaw_demand_rad;
        EXPECT_GE(r.t_s - 1.0, 2 * kPi / c.search.yaw_rate_rad_s * 0.95) << "before a full turn";
      }
    }
    farthest = std::hypot(sim.plant.north_m, sim.plant.east_m);
    std::printf("[homing] target at 14 m, %s: %s after %.0f s, %.1f m from the start\n",
                pattern == SearchPattern::kSpin ? "spin" : "expanding square",
                found ? "found" : "not found", sim.nowS() - 1.0, farthest);
    if (pattern == SearchPattern::kSpin) {
      EXPECT_FALSE(found);
      EXPECT_FALSE(first_leg);
      continue;
    }
    ASSERT_TRUE(found);
    ASSERT_TRUE(first_leg);
    EXPECT_NEAR(wrapPi(first_leg_yaw), 0.0, 0.2);  // a full turn from heading 0
    ASSERT_TRUE(sim.runUntil(HomingState::kHome, 60.0));
    sim.run(40.0);
    EXPECT_NEAR(sim.history.back().range_m, c.home.standoff_m, 0.2);
  }
}

// The legs: 1, 1, 2, 2 ... x leg_s, each 90 degrees on (the spin turns right: +90), a full
// turn at each corner, max_legs of them, then spinning in place.
TEST(HomingController, ExpandingSquareLegsGrowAndTurn) {
  ControllerConfig c = testConfig();
  c.search.depths_m = {1.0};
  c.search.pattern = SearchPattern::kExpandingSquare;
  c.search.leg_s = 5.0;
  c.search.max_legs = 4;
  Sim sim(c);
  sim.world.target_present = false;
  sim.run(400.0);
  struct Leg {
    double start_s, end_s, heading;
  };
  // On a leg the yaw demand stays put (spinning, it moves every step).
  std::vector<Leg> legs;
  bool on = false;
  for (std::size_t i = 1; i < sim.history.size(); ++i) {
    const auto& r = sim.history[i];
    const bool leg = r.out.yaw_demand_rad == sim.history[i - 1].out.yaw_demand_rad;
    if (leg && !on) legs.push_back({sim.history[i - 1].t_s, r.t_s, r.out.yaw_demand_rad});
    if (leg) legs.back().end_s = r.t_s;
    on = leg;
  }
  ASSERT_EQ(legs.size(), 4U);
  const double want_s[4] = {5.0, 5.0, 10.0, 10.0};
  for (std::size_t i = 0; i < legs.size(); ++i) {
    EXPECT_NEAR(legs[i].end_s - legs[i].start_s, want_s[i], 0.6) << "leg " << i;
    if (i > 0) {
      EXPECT_NEAR(wrapPi(legs[i].heading - legs[i - 1].heading), kPi / 2, 1e-9) << "leg " << i;
      // A full turn (31 s at 0.2 rad/s) between legs.
      EXPECT_GE(legs[i].start_s - legs[i - 1].end_s, 2 * kPi / 0.2 * 0.95) << "leg " << i;
    }
  }
  EXPECT_EQ(sim.history.back().state, HomingState::kSearch);
  EXPECT_NEAR(sim.plant.r, 0.2, 0.01);  // spinning in place after the last leg
}

// search.give_up_s: a search that finds nothing ends in SAFE (abort: the failsafe's
// abort_action, surface by default), latched.
TEST(HomingController, SearchGivesUpAfterTheConfiguredTime) {
  ControllerConfig c = testConfig();
  c.search.give_up_s = 30.0;
  Sim sim(c);
  sim.world.target_present = false;
  sim.run(29.9);
  EXPECT_EQ(sim.history.back().state, HomingState::kSearch);
  sim.run(0.2);
  EXPECT_EQ(sim.history.back().state, HomingState::kSafe);
  EXPECT_EQ(sim.history.back().out.failsafe.cause, kReasonAbort);
  sim.world.target_present = true;
  sim.run(5.0);
  EXPECT_EQ(sim.history.back().state, HomingState::kSafe);  // latched
}

// The depth list is stepped through after each full turn: 1 m, then 2 m after 2 pi of yaw.
TEST(HomingController, SearchStepsDepthAfterEachFullTurn) {
  Sim sim(testConfig());
  sim.world.target_present = false;
  double turned = 0.0;
  double last_yaw = sim.plant.yaw_rad;
  int index = 0;
  int steps = 0;
  while (index == 0 && steps++ < 2000) {
    const auto& rec = sim.step();
    turned += wrapPi(sim.plant.yaw_rad - last_yaw);
    last_yaw = sim.plant.yaw_rad;
    index = static_cast<int>(rec.out.search_depth_index);
    if (index == 0) {
      EXPECT_EQ(rec.out.depth_demand_m, 1.0);
    }
  }
  ASSERT_EQ(index, 1);
  EXPECT_NEAR(turned, 2 * kPi, 0.05);  // stepped when the measured yaw completed a turn
  EXPECT_EQ(sim.history.back().out.depth_demand_m, 2.0);
  // The depth controller takes the vehicle there.
  sim.run(15.0);
  EXPECT_NEAR(sim.plant.depth_m, 2.0, 0.1);
}

TEST(HomingController, SearchStepsDepthOnATimerAndWrapsAround) {
  ControllerConfig c = testConfig();
  c.search.depth_step = DepthStep::kTimer;
  c.search.step_period_s = 5.0;
  Sim sim(c);
  sim.world.target_present = false;
  sim.run(4.9);
  EXPECT_EQ(sim.history.back().out.search_depth_index, 0U);
  sim.run(0.2);
  EXPECT_EQ(sim.history.back().out.search_depth_index, 1U);
  sim.run(10.0);
  EXPECT_EQ(sim.history.back().out.search_depth_index, 0U);  // 3 depths: 0, 1, 2, 0
}

// The yaw demand never leads the vehicle by more than max_yaw_lead_rad, even if the vehicle
// cannot turn (here: the plant's yaw is frozen).
TEST(HomingController, SearchYawDemandWaitsForTheVehicle) {
  Sim sim(testConfig());
  sim.world.target_present = false;
  for (int i = 0; i < 200; ++i) {
    const auto& rec = sim.step([](ControllerInputs& in) {
      in.attitude.yaw_rad = 0.3;
      in.attitude.yaw_rate_rad_s = 0.0;
    });
    ASSERT_LE(std::abs(wrapPi(rec.out.yaw_demand_rad - 0.3)), 0.5 + 1e-12);
  }
}

// ---- Transitions ------------------------------------------------------------------------------

TEST(HomingController, SearchGoesToAlignOnlyOnAConfidentFreshEstimate) {
  Sim sim(testConfig());
  placeTarget(sim, 10 * kDeg, 5.0);
  // Low confidence: not seen.
  EXPECT_EQ(sim.step([](ControllerInputs& in) { in.target.confidence = 0.3; }).state,
            HomingState::kSearch);
  // Stale estimate (0.6 s old, limit 0.5 s): not seen.
  EXPECT_EQ(sim.step([](ControllerInputs& in) { in.target.t_ns -= 600'000'000; }).state,
            HomingState::kSearch);
  // Fresh and confident: ALIGN, and the yaw demand points at the target.
  const auto& rec = sim.step();
  EXPECT_EQ(rec.state, HomingState::kAlign);
  EXPECT_TRUE(rec.out.target_seen);
  EXPECT_NEAR(rec.out.bearing_rad, 10 * kDeg, 0.01);
  EXPECT_NEAR(wrapPi(rec.out.yaw_demand_rad - (sim.plant.yaw_rad + 10 * kDeg)), 0.0, 0.02);
}

// ALIGN -> HOME needs |bearing| within tolerance for the whole dwell (1 s); leaving the
// tolerance restarts the dwell.
TEST(HomingController, AlignNeedsTheBearingWithinToleranceForTheDwell) {
  ControllerConfig c = testConfig();
  Sim sim(c);
  placeTarget(sim, 2 * kDeg, 5.0);
  auto at_bearing = [&](double bearing) {
    return sim.step([&](ControllerInputs& in) {
      in.target.p_vehicle_target_m = {5.0 * std::cos(bearing), 5.0 * std::sin(bearing), 0.0};
    });
  };
  EXPECT_EQ(at_bearing(2 * kDeg).state, HomingState::kAlign);
  for (int i = 0; i < 15; ++i) EXPECT_EQ(at_bearing(2 * kDeg).state, HomingState::kAlign);
  EXPECT_EQ(at_bearing(8 * kDeg).state, HomingState::kAlign);  // out: dwell restarts
  // Within tolerance from this step: 20 more steps (0.95 s later) is not enough...
  for (int i = 0; i < 20; ++i) ASSERT_EQ(at_bearing(-3 * kDeg).state, HomingState::kAlign) << i;
  EXPECT_EQ(at_bearing(-3 * kDeg).state, HomingState::kHome);  // ...1.0 s later is
}

// ALIGN rides out target.lost_grace_s unseen (as LOST would: heading held, no surge or
// sway), then LOST; seen again, ALIGN.
TEST(HomingController, AlignLosesTheTargetToLostThenBackToAlign) {
  ControllerConfig c = testConfig();
  c.lost.return_speed_m_s = 0.0;          // no return to the dead-reckoned target (LostReturns...)
  ASSERT_GT(c.target.lost_grace_s, 0.0);  // the default
  Sim sim(c);
  placeTarget(sim, 20 * kDeg, 5.0);
  ASSERT_EQ(sim.step().state, HomingState::kAlign);
  const double demand = sim.history.back().out.yaw_demand_rad;
  sim.world.target_present = false;
  const int grace_steps = static_cast<int>(std::llround(c.target.lost_grace_s / c.period_s));
  for (int i = 0; i < grace_steps; ++i) {
    const auto& r = sim.step();
    ASSERT_EQ(r.state, HomingState::kAlign) << "step " << i;
    EXPECT_DOUBLE_EQ(r.out.yaw_demand_rad, demand);
    EXPECT_EQ(r.out.wrench[kSurge], 0.0);
    EXPECT_EQ(r.out.wrench[kSway], 0.0);
  }
  const auto& lost = sim.step();
  EXPECT_EQ(lost.state, HomingState::kLost);
  // LOST holds the heading demanded last and demands no surge or sway.
  EXPECT_DOUBLE_EQ(lost.out.yaw_demand_rad, demand);
  EXPECT_EQ(lost.out.wrench[kSurge], 0.0);
  EXPECT_EQ(lost.out.wrench[kSway], 0.0);
  sim.world.target_present = true;
  EXPECT_EQ(sim.step().state, HomingState::kAlign);
}

// The edge of the detection range: the target seen one frame in three. ALIGN and HOME ride
// it out (no LOST), and reach and keep HOME; with lost_grace_s 0, LOST flaps.
TEST(HomingController, AFlickeringTargetDoesNotFlapThroughLost) {
  for (const double grace : {2.0, 0.0}) {
    ControllerConfig c = testConfig();
    c.target.lost_grace_s = grace;
    Sim sim(c);
    placeTarget(sim, 10 * kDeg, 7.5);
    int lost = 0;
    int step = 0;
    const auto flicker = [&step](ControllerInputs& in) {
      if (step++ % 3 != 0) in.target.status = TrackStatus::kNone;
    };
    for (int i = 0; i < 400; ++i) lost += sim.step(flicker).state == HomingState::kLost ? 1 : 0;
    if (grace > 0.0) {
      EXPECT_EQ(lost, 0);
      EXPECT_EQ(sim.history.back().state, HomingState::kHome);
    } else {
      EXPECT_GT(lost, 50);
    }
  }
}

TEST(HomingController, LostGoesBackToSearchAfterTheTimeout) {
  Sim sim(testConfig());  // lost.timeout_s = 10
  placeTarget(sim, 0.0, 5.0);
  ASSERT_EQ(sim.step().state, HomingState::kAlign);
  sim.world.target_present = false;
  ASSERT_TRUE(
      sim.runUntil(HomingState::kLost, sim.controller().config().target.lost_grace_s + 0.1));
  sim.run(9.9);
  EXPECT_EQ(sim.history.back().state, HomingState::kLost);
  sim.run(0.15);
  EXPECT_EQ(sim.history.back().state, HomingState::kSearch);
}

// Docking: once the approach has been inside the blind range, a last estimate farther out
// (a lone pattern half out of the view near the board: scenario D) does not cancel the
// blind approach when the target is then lost; without having been inside, it is LOST.
TEST(HomingController, DockBlindRangeOnceReachedStaysEligible) {
  for (const bool reached : {true, false}) {
    ControllerConfig c = testConfig();
    c.home.standoff_m = 0.0;
    c.home.dock_blind_range_m = 1.1;
    c.home.dock_blind_timeout_s = 2.0;
    c.target.lost_grace_s = 0.0;  // LOST at once when not blind
    Sim sim(c);
    placeTarget(sim, 0.0, 3.0);
    ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
    const auto at = [](double x) {
      return [x](ControllerInputs& in) { in.target.p_vehicle_target_m = Eigen::Vector3d(x, 0, 0); };
    };
    if (reached) {
      EXPECT_EQ(sim.step(at(1.0)).state, HomingState::kHome);
    }
    EXPECT_EQ(sim.step(at(1.25)).state, HomingState::kHome);
    sim.world.target_present = false;
    EXPECT_EQ(sim.step().state, reached ? HomingState::kHome : HomingState::kLost) << reached;
  }
}

// The collision sensor must exceed the threshold (300): 300 itself is not contact.
TEST(HomingController, HomeGoesToDockedWhenTheCollisionAdcExceedsTheThreshold) {
  Sim sim(testConfig());
  placeTarget(sim, 0.0, 3.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 5.0));
  EXPECT_EQ(sim.step([](ControllerInputs& in) { in.collision_adc = 300; }).state,
            HomingState::kHome);
  EXPECT_EQ(sim.step([](ControllerInputs& in) { in.collision_adc = 301; }).state,
            HomingState::kDocked);
  // While the bumper reads contact, DOCKED stays: the target disappearing from the camera
  // (it always does this close) does not change it.
  sim.world.target_present = false;
  for (int i = 0; i < 400; ++i) {
    ASSERT_EQ(sim.step([](ControllerInputs& in) { in.collision_adc = 900; }).state,
              HomingState::kDocked)
        << "step " << i;
  }
}

// stop, hold and back_off are final: DOCKED stays without contact until reset().
TEST(HomingController, DockedIsFinalWithoutPress) {
  for (const DockedAction action :
       {DockedAction::kStop, DockedAction::kHold, DockedAction::kBackOff}) {
    ControllerConfig c = testConfig();
    c.docked.action = action;
    Sim sim(c);
    placeTarget(sim, 0.0, 3.0);
    ASSERT_TRUE(sim.runUntil(HomingState::kHome, 5.0));
    ASSERT_EQ(sim.step([](ControllerInputs& in) { in.collision_adc = 900; }).state,
              HomingState::kDocked);
    sim.world.target_present = false;
    sim.run(20.0);
    EXPECT_EQ(sim.history.back().state, HomingState::kDocked);
    sim.controller().reset();
    EXPECT_EQ(sim.step().state, HomingState::kSearch);
  }
}

// press: contact that comes back within docked.contact_loss_s (a bounce) keeps DOCKED;
// contact absent for longer ends it: LOST, reversing for backoff_s, then holding.
TEST(HomingController, PressEndsOnALostContactAndBacksOff) {
  ControllerConfig c = testConfig();
  c.lost.return_speed_m_s = 0.0;                     // holding after the back-off, not returning
  ASSERT_EQ(c.docked.action, DockedAction::kPress);  // the default
  Sim sim(c);
  placeTarget(sim, 0.0, 3.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 5.0));
  const auto contact = [](ControllerInputs& in) { in.collision_adc = 900; };
  const auto free = [](ControllerInputs& in) { in.collision_adc = 60; };
  const auto& docked = sim.step(contact);
  ASSERT_EQ(docked.state, HomingState::kDocked);
  EXPECT_EQ(docked.out.wrench[kSurge], c.docked.press_surge_n);
  sim.world.target_present = false;
  const int loss_steps = static_cast<int>(std::floor(c.docked.contact_loss_s / c.period_s));
  // A bounce just shorter than the limit, then contact again: still DOCKED, still pressing.
  for (int i = 0; i < loss_steps; ++i) {
    const auto& r = sim.step(free);
    ASSERT_EQ(r.state, HomingState::kDocked) << "step " << i;
    EXPECT_EQ(r.out.wrench[kSurge], c.docked.press_surge_n);
  }
  ASSERT_EQ(sim.step(contact).state, HomingState::kDocked);
  // Now longer than the limit: LOST, with the reverse force.
  int steps = 0;
  while (sim.step(free).state == HomingState::kDocked) {
    ASSERT_LE(++steps, loss_steps + 2);
  }
  EXPECT_GT(steps, loss_steps - 1);
  EXPECT_EQ(sim.history.back().state, HomingState::kLost);
  EXPECT_EQ(sim.history.back().out.wrench[kSurge], -c.docked.backoff_surge_n);
  sim.run(c.docked.backoff_s - 0.1);
  EXPECT_EQ(sim.history.back().state, HomingState::kLost);
  EXPECT_EQ(sim.history.back().out.wrench[kSurge], -c.docked.backoff_surge_n);
  sim.run(0.2);
  EXPECT_EQ(sim.history.back().out.wrench[kSurge], 0.0);
  EXPECT_LT(sim.plant.u, 0.0);  // it did move back
}

TEST(HomingController, DockedActions) {
  for (const DockedAction action :
       {DockedAction::kPress, DockedAction::kStop, DockedAction::kHold, DockedAction::kBackOff}) {
    ControllerConfig c = testConfig();
    c.docked.action = action;
    Sim sim(c);
    placeTarget(sim, 0.0, 3.0);
    ASSERT_TRUE(sim.runUntil(HomingState::kHome, 5.0));
    const auto& docked = sim.step([](ControllerInputs& in) { in.collision_adc = 900; });
    ASSERT_EQ(docked.state, HomingState::kDocked);
    switch (action) {
      case DockedAction::kPress:
        EXPECT_EQ(docked.out.wrench[kSurge], c.docked.press_surge_n);
        break;
      case DockedAction::kStop:
        EXPECT_TRUE(allZero(docked.out));
        break;
      case DockedAction::kHold:
        EXPECT_EQ(docked.out.wrench[kSurge], 0.0);
        break;
      case DockedAction::kBackOff: {
        EXPECT_EQ(docked.out.wrench[kSurge], -c.docked.backoff_surge_n);
        sim.run(c.docked.backoff_s - 0.1);
        EXPECT_EQ(sim.history.back().out.wrench[kSurge], -c.docked.backoff_surge_n);
        sim.run(0.2);
        EXPECT_EQ(sim.history.back().out.wrench[kSurge], 0.0);
        EXPECT_LT(sim.plant.u, 0.0);  // it did move back
        break;
      }
    }
  }
}

// ---- Failsafes through the controller -----------------------------------------------------

// From full-power homing, the kill switch zeroes every thruster in the same step, and SAFE
// stays (latched) after the switch is released, until the latch is cleared.
TEST(HomingController, KillSwitchZeroesThrustersAtOnceAndLatches) {
  Sim sim(testConfig());
  placeTarget(sim, 0.0, 8.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 5.0));
  sim.run(1.0);
  ASSERT_GT(sim.history.back().out.thrusters.cwiseAbs().maxCoeff(), 0.3);
  const auto& killed = sim.step([](ControllerInputs& in) { in.kill_switch = true; });
  EXPECT_EQ(killed.state, HomingState::kSafe);
  EXPECT_TRUE(allZero(killed.out));
  EXPECT_EQ(killed.out.failsafe.action, FailsafeAction::kKill);
  sim.run(5.0);  // released
  EXPECT_EQ(sim.history.back().state, HomingState::kSafe);
  EXPECT_TRUE(allZero(sim.history.back().out));
  sim.controller().clearFailsafeLatches();
  EXPECT_EQ(sim.step().state, HomingState::kSearch);  // a fresh start, one step of it
  EXPECT_EQ(sim.step().state, HomingState::kAlign);   // the target is in view
}

// Before the first depth sample there is no depth (the inputs say 0 m): no heave, and the
// first sample does not kick the PID's derivative into its integral. The vehicle is at its
// demanded depth, so the heave stays near 0 (found in scenario D: ~10 N wound in, the vehicle
// held 0.15 m too deep).
TEST(HomingController, NoDepthNoHeaveAndNoKickOnTheFirstSample) {
  Sim sim(testConfig());
  sim.world.target_present = false;
  sim.plant.depth_m = 1.0;  // the first search depth
  for (int i = 0; i < 3; ++i) {
    const auto& rec = sim.step([](ControllerInputs& in) {
      in.depth_m = 0.0;
      in.depth_t_ns = kNeverNs;
    });
    EXPECT_EQ(rec.out.wrench[kHeave], 0.0);
  }
  double worst = 0.0;
  for (int i = 0; i < 100; ++i) worst = std::max(worst, std::abs(sim.step().out.wrench[kHeave]));
  EXPECT_LT(worst, 2.5);  // the plant has no Coriolis terms: the model spins off it
  EXPECT_NEAR(sim.plant.depth_m, 1.0, 0.01);
}

TEST(HomingController, LeakSurfacesWithUpThrustOnly) {
  Sim sim(testConfig());
  sim.plant.depth_m = 3.0;
  sim.world.target_present = false;
  const auto& rec = sim.step([](ControllerInputs& in) { in.leak = true; });
  EXPECT_EQ(rec.state, HomingState::kSafe);
  EXPECT_EQ(rec.out.wrench[kHeave], -testConfig().safe.surface_heave_n);
  EXPECT_NEAR(rec.out.achieved[kHeave], -testConfig().safe.surface_heave_n, 1e-9);
  for (const int axis : {kSurge, kSway, kYaw}) EXPECT_NEAR(rec.out.achieved[axis], 0.0, 1e-9);
  sim.run(20.0);
  EXPECT_EQ(sim.plant.depth_m, 0.0);  // at the surface
  EXPECT_EQ(sim.history.back().state, HomingState::kSafe);
}

TEST(HomingController, EachSilentSensorLeadsToSafe) {
  using Edit = void (*)(ControllerInputs&, std::int64_t);
  const Edit edits[] = {
      [](ControllerInputs& in, std::int64_t since) { in.attitude.t_ns = since; },
      [](ControllerInputs& in, std::int64_t since) { in.depth_t_ns = since; },
      [](ControllerInputs& in, std::int64_t since) { in.camera_t_ns = since; },
  };
  for (const Edit edit : edits) {
    Sim sim(testConfig());
    placeTarget(sim, 0.0, 4.0);
    ASSERT_TRUE(sim.runUntil(HomingState::kHome, 5.0));
    const std::int64_t since = static_cast<std::int64_t>(sim.nowS() * 1e9);
    // Silent for 0.45 s: fine (the shortest timeout, the IMU's, is 0.5 s)...
    for (int i = 0; i < 9; ++i) {
      ASSERT_NE(sim.step([&](ControllerInputs& in) { edit(in, since); }).state, HomingState::kSafe);
    }
    // ...silent for 1.05 s: SAFE (every timeout passed), thrusters off (sensor_silent_action).
    for (int i = 0; i < 13; ++i) sim.step([&](ControllerInputs& in) { edit(in, since); });
    EXPECT_EQ(sim.history.back().state, HomingState::kSafe);
    EXPECT_TRUE(allZero(sim.history.back().out));
  }
}

TEST(HomingController, CanBusOffIsSafeAndRecoversToSearch) {
  Sim sim(testConfig());
  placeTarget(sim, 0.0, 4.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 5.0));
  for (int i = 0; i < 10; ++i) {
    const auto& rec = sim.step([](ControllerInputs& in) { in.can_bus_off = true; });
    ASSERT_EQ(rec.state, HomingState::kSafe);
    ASSERT_TRUE(allZero(rec.out));
  }
  // The bus is back: SAFE for can_recovery_s (1 s: 20 steps), then a fresh SEARCH, which
  // finds the target in view at the next step.
  for (int i = 0; i < 20; ++i) ASSERT_EQ(sim.step().state, HomingState::kSafe) << i;
  EXPECT_EQ(sim.step().state, HomingState::kSearch);
  EXPECT_EQ(sim.step().state, HomingState::kAlign);
}

// Over the depth limit the heave becomes an ascent while the state (here HOME) carries on.
TEST(HomingController, DepthLimitAscendsWithoutChangingState) {
  Sim sim(testConfig());
  placeTarget(sim, 0.0, 4.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 5.0));
  const auto& rec = sim.step([](ControllerInputs& in) { in.depth_m = 20.5; });
  EXPECT_EQ(rec.state, HomingState::kHome);
  EXPECT_EQ(rec.out.failsafe.action, FailsafeAction::kAscend);
  EXPECT_EQ(rec.out.wrench[kHeave], -testConfig().depth.ascend_heave_n);
}

TEST(HomingController, MissionTimeLimitEndsInSafe) {
  ControllerConfig c = testConfig();
  c.failsafe.mission_time_limit_s = 30.0;
  Sim sim(c);
  sim.world.target_present = false;
  sim.run(29.9);
  EXPECT_EQ(sim.history.back().state, HomingState::kSearch);
  sim.run(0.2);
  EXPECT_EQ(sim.history.back().state, HomingState::kSafe);
  EXPECT_EQ(sim.history.back().out.failsafe.cause, kReasonMissionTime);
}

// One NaN yaw sample while aligning: no command goes non-finite, and the next good sample
// steers at the target again.
TEST(HomingController, ANonFiniteYawSampleDoesNotPoisonTheDemand) {
  Sim sim(testConfig());
  placeTarget(sim, 20 * kDeg, 5.0);
  ASSERT_EQ(sim.step().state, HomingState::kAlign);
  const auto& bad = sim.step([](ControllerInputs& in) { in.attitude.yaw_rad = NAN; });
  EXPECT_TRUE(bad.out.thrusters.allFinite());
  EXPECT_TRUE(std::isfinite(bad.out.yaw_demand_rad));
  const auto& good = sim.step();
  EXPECT_NEAR(wrapPi(good.out.yaw_demand_rad - (sim.plant.yaw_rad + good.out.bearing_rad)), 0.0,
              0.05);
  EXPECT_NE(good.out.wrench[kYaw], 0.0);
}

TEST(HomingController, AbortIsSafe) {
  Sim sim(testConfig());
  sim.step();
  sim.controller().abort();
  EXPECT_EQ(sim.step().state, HomingState::kSafe);
}

// ---- Closed loop on the plant ---------------------------------------------------------------

// Every thruster command of a run within [-1, 1].
void expectCommandsInRange(const std::vector<test::Record>& h) {
  double worst = 0.0;
  for (const auto& r : h) worst = std::max(worst, r.out.thrusters.cwiseAbs().maxCoeff());
  EXPECT_LE(worst, 1.0);
}

double maxAbs(const std::vector<test::Record>& h, std::size_t from, double test::Record::*field) {
  double m = 0.0;
  for (std::size_t i = from; i < h.size(); ++i) m = std::max(m, std::abs(h[i].*field));
  return m;
}

// The target 6 m away at a bearing of 120 degrees, outside the camera's view: the search
// spin finds it, ALIGN turns to it, HOME closes in and holds the 2 m stand-off.
TEST(HomingClosedLoop, SearchFindsAlignsAndHoldsTheStandoff) {
  Sim sim(testConfig());
  placeTarget(sim, 120 * kDeg, 6.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kAlign, 30.0));
  const double found_s = sim.nowS();
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 20.0));
  const double home_s = sim.nowS();
  sim.run(60.0);
  const std::size_t last20 = sim.history.size() - 400;
  const double worst_range = maxAbs(sim.history, last20, &test::Record::range_m);
  double worst_range_err = 0.0;
  for (std::size_t i = last20; i < sim.history.size(); ++i) {
    worst_range_err = std::max(worst_range_err, std::abs(sim.history[i].range_m - 2.0));
    ASSERT_EQ(sim.history[i].state, HomingState::kHome);
  }
  const double worst_bearing = maxAbs(sim.history, last20, &test::Record::bearing_rad);
  std::printf(
      "[homing] found at %.1f s, HOME at %.1f s; last 20 s: range error <= %.3f m "
      "(max range %.2f), |bearing| <= %.2f deg\n",
      found_s - 1.0, home_s - 1.0, worst_range_err, worst_range, worst_bearing / kDeg);
  EXPECT_LE(worst_range_err, 0.2);
  EXPECT_LE(worst_bearing, testConfig().align.tolerance_rad);
  expectCommandsInRange(sim.history);
}

// The paper's experiment B: during the stand-off the target moves 1.5 m to the left, then to
// the right, then back, at 0.1 m/s; the yaw keeps it ahead and the range stays near 2 m.
TEST(HomingClosedLoop, FollowsATargetMovingSideways) {
  Sim sim(testConfig());
  placeTarget(sim, 0.0, 4.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
  sim.run(30.0);
  const Eigen::Vector3d start = sim.world.target_m;
  const double speed = 0.1;
  double worst_bearing = 0.0;
  double worst_range = 0.0;
  // Left 15 s, right 30 s, left 15 s (east is the vehicle's right at heading 0).
  for (int i = 0; i < 1200; ++i) {
    const double t = i * 0.05;
    const double offset = t < 15   ? -speed * t
                          : t < 45 ? -1.5 + speed * (t - 15)
                                   : 1.5 - speed * (t - 45);
    sim.world.target_m.y() = start.y() + offset;
    const auto& r = sim.step();
    ASSERT_EQ(r.state, HomingState::kHome) << t;
    worst_bearing = std::max(worst_bearing, std::abs(r.bearing_rad));
    worst_range = std::max(worst_range, std::abs(r.range_m - 2.0));
  }
  std::printf(
      "[homing] target moving sideways at 0.1 m/s: |bearing| <= %.2f deg, range error "
      "<= %.3f m\n",
      worst_bearing / kDeg, worst_range);
  EXPECT_LE(worst_bearing, 10 * kDeg);
  EXPECT_LE(worst_range, 0.3);
  expectCommandsInRange(sim.history);
}

// A 0.15 m/s cross current pushes the vehicle sideways: the integrators and the sway loop
// still hold the stand-off and keep the target ahead.
TEST(HomingClosedLoop, HoldsTheStandoffInACrossCurrent) {
  Sim sim(testConfig());
  sim.plant.current_m_s = {0.0, 0.15};
  placeTarget(sim, 0.0, 5.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
  sim.run(90.0);
  double worst = 0.0;
  double worst_bearing = 0.0;
  for (std::size_t i = sim.history.size() - 400; i < sim.history.size(); ++i) {
    worst = std::max(worst, std::abs(sim.history[i].range_m - 2.0));
    worst_bearing = std::max(worst_bearing, std::abs(sim.history[i].bearing_rad));
    ASSERT_EQ(sim.history[i].state, HomingState::kHome);
  }
  std::printf("[homing] cross current 0.15 m/s: range error <= %.3f m, |bearing| <= %.2f deg\n",
              worst, worst_bearing / kDeg);
  EXPECT_LE(worst, 0.2);
  EXPECT_LE(worst_bearing, 10 * kDeg);
}

// The target deeper than the vehicle: HOME brings the vehicle to the target's depth.
TEST(HomingClosedLoop, DepthFollowsTheTarget) {
  Sim sim(testConfig());
  placeTarget(sim, 0.0, 5.0);
  sim.world.target_m.z() = 2.5;  // vehicle at 1 m
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
  sim.run(40.0);
  EXPECT_NEAR(sim.plant.depth_m, 2.5, 0.05);
  EXPECT_NEAR(sim.history.back().out.depth_demand_m, 2.5, 0.05);
}

// The paper's experiment A: the target is removed during the stand-off (LOST, then SEARCH
// after the timeout) and put back (found again, 2 m held again).
TEST(HomingClosedLoop, TargetRemovedAndReplaced) {
  Sim sim(testConfig());
  placeTarget(sim, 0.0, 6.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
  sim.run(30.0);
  EXPECT_NEAR(sim.history.back().range_m, 2.0, 0.2);
  sim.world.target_present = false;
  EXPECT_EQ(sim.step().state, HomingState::kHome);  // within target.lost_grace_s
  ASSERT_TRUE(
      sim.runUntil(HomingState::kLost, sim.controller().config().target.lost_grace_s + 0.1));
  ASSERT_TRUE(sim.runUntil(HomingState::kSearch, 10.5));
  sim.run(5.0);
  sim.world.target_present = true;
  ASSERT_TRUE(sim.runUntil(HomingState::kAlign, 40.0));  // at most a turn and a bit
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 20.0));
  sim.run(40.0);
  EXPECT_EQ(sim.history.back().state, HomingState::kHome);
  EXPECT_NEAR(sim.history.back().range_m, 2.0, 0.2);
}

// A board across the north axis at the target, the bumper touching (and the sensor reading
// contact) from world.contact_m + 1 cm.
void putBoard(Sim& sim) {
  sim.plant.wall = true;
  sim.plant.wall_north_m = sim.world.target_m.x() - sim.world.contact_m + 0.02;
}

// The paper's experiment C: stand-off 0 docks. The camera loses the target inside 0.4 m; the
// controller keeps pushing (dock_min_surge_n) on the last heading until the collision sensor
// reads contact, then DOCKED presses the bumper on the board.
TEST(HomingClosedLoop, StandoffZeroDocksOnContact) {
  ControllerConfig c = testConfig();
  c.home.standoff_m = 0.0;
  Sim sim(c);
  placeTarget(sim, 15 * kDeg, 5.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
  ASSERT_TRUE(sim.runUntil(HomingState::kDocked, 60.0));
  const auto& rec = sim.history.back();
  EXPECT_LE(rec.range_m, 0.15 + 0.01);
  EXPECT_EQ(rec.out.wrench[kSurge], c.docked.press_surge_n);
  // It never went through LOST on the way in, though the camera lost the target.
  bool lost = false;
  for (const auto& r : sim.history) lost = lost || r.state == HomingState::kLost;
  EXPECT_FALSE(lost);
  std::printf("[homing] docked at %.1f s\n", sim.nowS() - 1.0);
}

// A dock that holds: against a sprung bumper and a board in still water, DOCKED presses for
// 20 s with the bumper in contact (after at most one bounce shorter than contact_loss_s)
// and the nose within 0.1 m of where it touched (the scenarios' criterion, over twice their
// 10 s). `hold` (heading and depth, no surge), the old default, lets the bumper's spring push
// the vehicle off the board while the state reads DOCKED.
// In a 0.15 m/s cross current neither holds (printed, not asserted: the controller has no
// estimate of the current, and the board no friction; issue 16's current estimate is the
// missing part): press drifts 0.43 m along the board and loses contact.
TEST(HomingClosedLoop, PressHoldsTheDockAgainstTheBumper) {
  struct Case {
    DockedAction action;
    double current_east_m_s;
  };
  for (const Case k : {Case{DockedAction::kPress, 0.0}, Case{DockedAction::kPress, 0.15},
                       Case{DockedAction::kHold, 0.0}, Case{DockedAction::kHold, 0.15}}) {
    ControllerConfig c = testConfig();
    c.home.standoff_m = 0.0;
    c.docked.action = k.action;
    Sim sim(c);
    sim.plant.current_m_s = {0.0, k.current_east_m_s};
    placeTarget(sim, 0.0, 5.0);
    putBoard(sim);
    ASSERT_TRUE(sim.runUntil(HomingState::kDocked, 60.0));
    const double east_at_contact = sim.plant.east_m;
    int in_contact = 0;
    int docked = 0;
    double worst_drift_m = 0.0;
    const int steps = static_cast<int>(std::llround(20.0 / c.period_s));
    for (int i = 0; i < steps; ++i) {
      const auto& r = sim.step();
      docked += r.state == HomingState::kDocked ? 1 : 0;
      in_contact += sim.inputs().collision_adc > c.docked.collision_threshold_adc ? 1 : 0;
      worst_drift_m = std::max(worst_drift_m, std::abs(sim.plant.east_m - east_at_contact));
    }
    std::printf(
        "[homing] %s, current %.2f m/s: 20 s after contact: %d/%d steps in contact, "
        "%d DOCKED, drift along the board <= %.3f m\n",
        k.action == DockedAction::kPress ? "press" : "hold", k.current_east_m_s, in_contact, steps,
        docked, worst_drift_m);
    if (k.current_east_m_s != 0.0) continue;
    if (k.action == DockedAction::kPress) {
      EXPECT_GE(in_contact, steps - static_cast<int>(c.docked.contact_loss_s / c.period_s));
      EXPECT_EQ(docked, steps);
      EXPECT_LE(worst_drift_m, 0.1);
    } else {
      EXPECT_LT(in_contact, steps / 2) << "hold kept contact: the test's bumper does not push";
    }
  }
}

// Pushed off the board for good (the board moves away 1 m): the dock ends after
// contact_loss_s, the vehicle backs off, sees the target again and docks again.
TEST(HomingClosedLoop, PressRedocksAfterTheContactIsLost) {
  ControllerConfig c = testConfig();
  c.home.standoff_m = 0.0;
  Sim sim(c);
  placeTarget(sim, 0.0, 5.0);
  putBoard(sim);
  ASSERT_TRUE(sim.runUntil(HomingState::kDocked, 60.0));
  sim.run(3.0);
  ASSERT_EQ(sim.history.back().state, HomingState::kDocked);
  sim.world.target_m.x() += 1.0;
  putBoard(sim);
  ASSERT_TRUE(sim.runUntil(HomingState::kLost, c.docked.contact_loss_s + 15.0));
  const double lost_s = sim.nowS();
  ASSERT_TRUE(sim.runUntil(HomingState::kDocked, 60.0)) << "not docked again";
  std::printf("[homing] contact lost: LOST %.1f s later... docked again after %.1f s\n",
              c.docked.contact_loss_s, sim.nowS() - lost_s);
  sim.run(5.0);
  EXPECT_EQ(sim.history.back().state, HomingState::kDocked);
  EXPECT_LE(sim.history.back().range_m, sim.world.contact_m);
}

// The field trial's failure: docking in a current. A 0.15 m/s cross current: the sway loop
// and the yaw integrator keep the target ahead until contact.
TEST(HomingClosedLoop, DocksInACrossCurrent) {
  ControllerConfig c = testConfig();
  c.home.standoff_m = 0.0;
  Sim sim(c);
  sim.plant.current_m_s = {0.0, 0.15};
  placeTarget(sim, 0.0, 5.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
  ASSERT_TRUE(sim.runUntil(HomingState::kDocked, 60.0));
  EXPECT_LE(sim.history.back().range_m, 0.16);
  std::printf("[homing] docked in a 0.15 m/s cross current at %.1f s\n", sim.nowS() - 1.0);
}

// Docking with a target too far off to reach blind: lost near the target beyond the blind
// timeout, the controller gives up to LOST.
TEST(HomingClosedLoop, DockBlindApproachTimesOut) {
  ControllerConfig c = testConfig();
  c.home.standoff_m = 0.0;
  c.home.dock_blind_timeout_s = 1.0;
  Sim sim(c);
  placeTarget(sim, 0.0, 3.0);
  sim.world.contact_m = 0.0;  // no contact is ever sensed
  sim.collision_adc_contact = 60;
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
  ASSERT_TRUE(sim.runUntil(HomingState::kLost, 60.0));
}

// ---- The current observer in LOST and SEARCH --------------------------------------------------

// The observer's model as the unit plant is: 40 kg with its added mass, 40 N per m/s of linear
// drag on both axes, no quadratic drag.
ControllerConfig plantModelConfig() {
  ControllerConfig c = testConfig();
  c.current.surge_mass_kg = 40.0;
  c.current.sway_mass_kg = 40.0;
  c.current.surge_linear_damping = 40.0;
  c.current.sway_linear_damping = 40.0;
  c.current.surge_quadratic_damping = 0.0;
  c.current.sway_quadratic_damping = 0.0;
  return c;
}

Eigen::Vector2d plantPosition(const Sim& sim) { return {sim.plant.north_m, sim.plant.east_m}; }

// Holding the stand-off in a 0.2 m/s cross current, the observer learns the current; the
// target removed, LOST holds the vehicle where it lost it (crabbing into the current) instead
// of drifting 0.2 m/s x the timeout downstream; with the return off, it drifts.
TEST(HomingClosedLoop, LostHoldsAgainstTheCurrentInsteadOfDrifting) {
  for (const bool ret : {true, false}) {
    ControllerConfig c = plantModelConfig();
    if (!ret) c.lost.return_speed_m_s = 0.0;
    Sim sim(c);
    sim.plant.current_m_s = {0.0, 0.2};
    placeTarget(sim, 0.0, 5.0);
    ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
    sim.run(40.0);
    const ControllerOutput& home = sim.history.back().out;
    EXPECT_LT((home.current_world_m_s - sim.plant.current_m_s).norm(), 0.05)
        << home.current_world_m_s.transpose();
    EXPECT_LT(home.current_sigma_m_s, c.current.use_below_sigma_m_s);
    sim.world.target_present = false;
    ASSERT_TRUE(sim.runUntil(HomingState::kLost, c.target.lost_grace_s + 0.1));
    const Eigen::Vector2d at_loss = plantPosition(sim);
    double worst = 0.0;
    while (sim.step().state == HomingState::kLost) {
      worst = std::max(worst, (plantPosition(sim) - at_loss).norm());
    }
    EXPECT_EQ(sim.history.back().state, HomingState::kSearch);
    std::printf("[homing] LOST for %.0f s in 0.2 m/s, return %s: drift <= %.2f m\n",
                c.lost.timeout_s, ret ? "on" : "off", worst);
    if (ret) {
      EXPECT_LT(worst, 0.5);
    } else {
      EXPECT_GT(worst, 1.5);
    }
  }
}

// Lost before the current has settled (a target seen for one step): the dead-reckoned
// position is not trusted, and LOST holds heading and depth with no surge or sway, as without
// the observer.
TEST(HomingClosedLoop, LostHoldsWhileTheCurrentIsUnknown) {
  ControllerConfig c = plantModelConfig();
  Sim sim(c);
  sim.plant.current_m_s = {0.0, 0.2};
  placeTarget(sim, 20 * kDeg, 5.0);
  ASSERT_EQ(sim.step().state, HomingState::kAlign);
  EXPECT_TRUE(sim.history.back().out.target_position_valid);
  EXPECT_GT(sim.history.back().out.current_sigma_m_s, c.current.use_below_sigma_m_s);
  sim.world.target_present = false;
  ASSERT_TRUE(sim.runUntil(HomingState::kLost, c.target.lost_grace_s + 0.1));
  for (int i = 0; i < 40; ++i) {
    const auto& r = sim.step();
    ASSERT_EQ(r.state, HomingState::kLost);
    EXPECT_EQ(r.out.wrench[kSurge], 0.0);
    EXPECT_EQ(r.out.wrench[kSway], 0.0);
  }
}

// Lost 4.5 m from the target (the stand-off beyond the return range), LOST steers back
// towards the dead-reckoned target: heading at it, closing to lost.return_range_m, in a
// current across the line.
TEST(HomingClosedLoop, LostSteersBackTowardsTheDeadReckonedTarget) {
  ControllerConfig c = plantModelConfig();
  c.home.standoff_m = 4.5;
  c.lost.timeout_s = 30.0;
  Sim sim(c);
  sim.plant.current_m_s = {0.0, -0.15};
  placeTarget(sim, 0.0, 6.0);
  ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
  sim.run(40.0);
  ASSERT_NEAR(sim.history.back().range_m, 4.5, 0.2);
  sim.world.target_present = false;
  ASSERT_TRUE(sim.runUntil(HomingState::kLost, c.target.lost_grace_s + 0.1));
  sim.run(25.0);
  ASSERT_EQ(sim.history.back().state, HomingState::kLost);
  EXPECT_NEAR(sim.history.back().range_m, c.lost.return_range_m, 0.4);
  EXPECT_LT(std::abs(sim.history.back().bearing_rad), 10 * kDeg);
  // Seen again: ALIGN, as before.
  sim.world.target_present = true;
  EXPECT_EQ(sim.step().state, HomingState::kAlign);
}

// SEARCH after a loss in a current spins where it started instead of being carried away;
// with search.hold_position false it drifts with the water.
TEST(HomingClosedLoop, SearchHoldsItsPositionInACurrent) {
  for (const bool hold : {true, false}) {
    ControllerConfig c = plantModelConfig();
    c.search.hold_position = hold;
    c.lost.timeout_s = 2.0;
    Sim sim(c);
    sim.plant.current_m_s = {0.15, 0.15};
    placeTarget(sim, 0.0, 5.0);
    ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
    sim.run(40.0);
    sim.world.target_present = false;
    ASSERT_TRUE(sim.runUntil(HomingState::kSearch, c.target.lost_grace_s + c.lost.timeout_s + 1));
    const Eigen::Vector2d at_start = plantPosition(sim);
    double worst = 0.0;
    double turned = 0.0;
    double last_yaw = sim.plant.yaw_rad;
    for (int i = 0; i < 800; ++i) {  // 40 s: more than a full turn
      ASSERT_EQ(sim.step().state, HomingState::kSearch);
      worst = std::max(worst, (plantPosition(sim) - at_start).norm());
      turned += wrapPi(sim.plant.yaw_rad - last_yaw);
      last_yaw = sim.plant.yaw_rad;
    }
    EXPECT_GT(std::abs(turned), 2 * kPi);  // it still spins
    std::printf("[homing] SEARCH 40 s in 0.21 m/s, hold %s: drift <= %.2f m\n", hold ? "on" : "off",
                worst);
    if (hold) {
      EXPECT_LT(worst, 2.5);  // the plant has no Coriolis terms: the model spins off it
    } else {
      EXPECT_GT(worst, 5.0);
    }
  }
}

// ---- On the target's axis (home.axis_sigma_rad) ----------------------------------------------

// The angle between the face's normal and the line from the target to the vehicle (> 0: the
// vehicle to the normal's right, seen from above).
double viewingAngle(const Sim& sim) {
  const Eigen::Vector2d to_vehicle(sim.plant.north_m - sim.world.target_m.x(),
                                   sim.plant.east_m - sim.world.target_m.y());
  const Eigen::Vector2d& n = sim.world.face_normal_world;
  return std::atan2(n.x() * to_vehicle.y() - n.y() * to_vehicle.x(), n.dot(to_vehicle));
}

// The face turned so that the vehicle sees it 40 degrees off its normal: with a normal known
// to 1 degree, the stand-off moves round towards the axis at the 2 m range, into the band
// where the axis law stops (within 10 degrees: seen face-on, the tracker's tilt is
// ambiguous); with no orientation (sigma infinite) or one too uncertain to use (above the
// gate) it holds the range where it is, the viewing angle unchanged.
TEST(HomingClosedLoop, StandoffMovesOntoTheTargetsAxis) {
  for (const double sigma : {1.0 * kDeg, 2.0 * testConfig().home.axis_sigma_rad,
                             std::numeric_limits<double>::infinity()}) {
    Sim sim(testConfig());
    placeTarget(sim, 0.0, 4.0);
    const double a = 40 * kDeg;  // the normal from south towards east: the vehicle is 40 deg off
    sim.world.face_normal_world = {-std::cos(a), std::sin(a)};
    sim.world.face_sigma_rad = sigma;
    const double start = viewingAngle(sim);
    ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
    sim.run(60.0);
    const auto& r = sim.history.back();
    std::printf(
        "[homing] axis, normal sigma %.1f deg: viewing angle %.1f -> %.1f deg, range "
        "%.2f m, bearing %.2f deg\n",
        sigma / kDeg, start / kDeg, viewingAngle(sim) / kDeg, r.range_m, r.bearing_rad / kDeg);
    EXPECT_EQ(r.state, HomingState::kHome);
    EXPECT_NEAR(r.range_m, 2.0, 0.1);
    EXPECT_LT(std::abs(r.bearing_rad), 3 * kDeg);
    if (sigma < testConfig().home.axis_sigma_rad) {
      EXPECT_LT(std::abs(viewingAngle(sim)), 10 * kDeg);
    } else {
      EXPECT_GT(std::abs(viewingAngle(sim)), 30 * kDeg);
    }
  }
}

// A 0.15 m/s current across the axis: on the axis law the integral holds the vehicle at the
// edge of the band where the law acts (within 10 degrees of the axis); without it the
// current carries it round the target until it is downstream, 90 degrees off.
TEST(HomingClosedLoop, StandoffHoldsTheViewingAngleInACrossCurrent) {
  double angle[2] = {0.0, 0.0};
  for (const bool axis : {true, false}) {
    Sim sim(testConfig());
    sim.plant.current_m_s = {0.0, 0.15};
    placeTarget(sim, 0.0, 5.0);
    sim.world.face_sigma_rad = axis ? 1.0 * kDeg : std::numeric_limits<double>::infinity();
    ASSERT_TRUE(sim.runUntil(HomingState::kHome, 10.0));
    sim.run(90.0);
    angle[axis ? 0 : 1] = viewingAngle(sim);
    EXPECT_EQ(sim.history.back().state, HomingState::kHome);
    EXPECT_NEAR(sim.history.back().range_m, 2.0, 0.2);
  }
  std::printf(
      "[homing] cross current 0.15 m/s: viewing angle %.1f deg on the axis law, %.1f "
      "deg without\n",
      angle[0] / kDeg, angle[1] / kDeg);
  EXPECT_LT(std::abs(angle[0]), 10 * kDeg);
  EXPECT_GT(std::abs(angle[1]), 45 * kDeg);
}

// Docking from 30 degrees off the axis: on the axis law it swings round onto the axis before
// the board and touches much nearer square (the heading along the board's normal) than the
// line-of-sight law, which comes straight in along the 30 degrees.
TEST(HomingClosedLoop, DockArrivesSquareOnTheAxis) {
  double heading[2] = {0.0, 0.0};
  for (const bool axis : {true, false}) {
    ControllerConfig c = testConfig();
    c.home.standoff_m = 0.0;
    c.home.axis_in_dock = true;
    Sim sim(c);
    // The vehicle 5 m from the target, 30 degrees off its axis (the board faces south).
    sim.world.target_m = {5.0 * std::cos(30 * kDeg), -5.0 * std::sin(30 * kDeg), 1.0};
    sim.plant.yaw_rad = std::atan2(sim.world.target_m.y(), sim.world.target_m.x());
    sim.world.face_sigma_rad = axis ? 1.0 * kDeg : std::numeric_limits<double>::infinity();
    putBoard(sim);
    sim.world.board_half_width_m = 1.0;
    ASSERT_TRUE(sim.runUntil(HomingState::kDocked, 60.0));
    heading[axis ? 0 : 1] = sim.plant.yaw_rad;
    const double lateral = sim.plant.east_m - sim.world.target_m.y();
    std::printf(
        "[homing] dock from 30 deg off the axis, %s: heading %.1f deg, %.3f m off the "
        "centre\n",
        axis ? "axis law" : "line of sight", sim.plant.yaw_rad / kDeg, lateral);
    EXPECT_LT(std::abs(lateral), 0.1);
  }
  EXPECT_LT(std::abs(heading[0]), 0.5 * std::abs(heading[1]));
}

// DOCKED with the board's normal known: kicked 6 degrees off square at contact (a gust, the
// bumper's moment), square_to_board turns the heading back square to the board (not to the
// heading of the contact) and presses along its normal; in still water the nose stays
// where it touched. In a 0.15 m/s current along the board it slides (printed, not
// asserted): the along-board force it keeps is the approach's integral of the axis offset
// and the line of sight's drift, a few newtons off after a 13 s approach, and nothing
// measures the slide once the camera is on the board.
TEST(HomingClosedLoop, PressSquareToTheBoardHoldsTheNose) {
  for (const double current : {0.0, 0.15}) {
    ControllerConfig c = testConfig();
    c.home.standoff_m = 0.0;
    Sim sim(c);
    sim.plant.current_m_s = {0.0, current};
    placeTarget(sim, 0.0, 5.0);
    putBoard(sim);
    sim.world.face_sigma_rad = 1.0 * kDeg;
    ASSERT_TRUE(sim.runUntil(HomingState::kDocked, 60.0));
    sim.plant.yaw_rad += 6 * kDeg;
    const double east_at_contact = sim.plant.east_m;
    int in_contact = 0;
    int docked = 0;
    double drift = 0.0;
    const int steps = static_cast<int>(std::llround(20.0 / c.period_s));
    for (int i = 0; i < steps; ++i) {
      docked += sim.step().state == HomingState::kDocked ? 1 : 0;
      in_contact += sim.inputs().collision_adc > c.docked.collision_threshold_adc ? 1 : 0;
      drift = std::max(drift, std::abs(sim.plant.east_m - east_at_contact));
    }
    std::printf(
        "[homing] press square to the board, current %.2f m/s: 20 s: heading %.2f deg, "
        "%d/%d in contact, drift along the board <= %.3f m\n",
        current, sim.plant.yaw_rad / kDeg, in_contact, steps, drift);
    if (current != 0.0) continue;
    EXPECT_EQ(docked, steps);
    EXPECT_GE(in_contact, steps - static_cast<int>(c.docked.contact_loss_s / c.period_s));
    EXPECT_LT(std::abs(sim.plant.yaw_rad), 0.5 * kDeg);
    EXPECT_LE(drift, 0.03);
  }
}

}  // namespace
}  // namespace ssl::control
