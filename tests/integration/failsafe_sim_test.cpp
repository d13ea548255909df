// The failsafes through the whole service on the simulator (issues 6 and 9). Each test lets
// the service find the target and home on it (lock-step, the vehicle 4 m from the target,
// facing it), injects one fault into the simulated vehicle at kFaultS — its switches, its
// CAN nodes, its camera, its bus — and checks the stated outcome on what the ESCs apply
// (the simulator's side of the bus), not only on what the controller decided.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "control/failsafe.hpp"
#include "hal/mock/mock_gpio.hpp"
#include "homing_service.hpp"
#include "service_runner.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim_io/sim_yaml.hpp"
#include "sim_params.hpp"

namespace ssl::auv_homing {
namespace {

using control::HomingState;

constexpr double kFaultS = 8.0;  // HOME is reached by ~4 s in this world
// One control period (50 ms) plus the CAN slot and the ESCs' reaction: "at once".
constexpr double kAtOnceS = 0.1;

struct Rec {
  double t_s = 0.0;
  HomingState state = HomingState::kSearch;
  std::uint32_t cause = 0;
  std::uint32_t active = 0;
  double surge_n = 0.0;  // the controller's demand (X), steered by the estimate
  double sway_n = 0.0;   // (Y)
  double heave_n = 0.0;  // the controller's demand (Z, > 0 down)
  double esc_max = 0.0;  // the largest |command| the ESCs apply
  double true_depth_m = 0.0;
  std::uint64_t deadline_misses = 0;  // the control schedule's count, as telemetry logs it
};

class FailsafeSim : public ::testing::Test {
 protected:
  // `tune` changes the parameters before the service is built, `tune_sim` the simulated
  // vehicle and world before they are.
  void build(double standoff_m = 2.0, const std::function<void(ServiceParams&)>& tune = {},
             const std::function<void(sim::SimConfig&)>& tune_sim = {}) {
    auto cfg = sim_io::loadSimConfig(SSL_SOURCE_DIR "/sim/config/starbug.yaml",
                                     SSL_SOURCE_DIR "/tests/integration/worlds/facing.yaml");
    ASSERT_TRUE(cfg) << cfg.error().message;
    sim_config_ = *cfg;
    if (tune_sim) tune_sim(sim_config_);
    auto w = sim::SimWorld::create(sim_config_, 1);
    ASSERT_TRUE(w) << w.error().message;
    world_ = std::make_unique<sim::SimWorld>(std::move(w).value());
    clock_ = std::make_unique<sim::SimTimeClock>(*world_);
    hal_ = std::make_unique<sim::SimHal>(*world_, *clock_, nodes_);
    ASSERT_TRUE(applySimVehicle(sim_config_, nodes_, params_));
    params_.can.node.node_id = 1;
    params_.controller.home.standoff_m = standoff_m;
    params_.controller.failsafe.esc_timeout_s = 1.0;  // as config/auv-homing.yaml
    if (tune) tune(params_);
    io_ = ServiceIo{&hal_->camera(), &hal_->canBus(), &kill_, &leak_, nullptr};
    auto s = HomingService::create(params_, io_, clock_->nowNs());
    ASSERT_TRUE(s) << s.error().message;
    service_ = std::move(s).value();
  }

  [[nodiscard]] double nowS() const { return 1e-9 * static_cast<double>(clock_->nowNs()); }

  // Runs lock-step until `seconds`, calling `schedule(t_s)` before every tick (the faults);
  // `starved` (RunOptions::starved) skips the named threads' steps.
  void run(double seconds, const std::function<void(double)>& schedule,
           const std::function<bool(ServiceThread, double t_s)>& starved = {}) {
    ASSERT_NE(service_, nullptr) << "build() failed";
    RunOptions ro;
    if (starved) {
      ro.starved = [&](ServiceThread th, std::int64_t now_ns) {
        return starved(th, 1e-9 * static_cast<double>(now_ns));
      };
    }
    ro.control_rate_hz = 20.0;
    ro.duration_ns = static_cast<std::int64_t>(seconds * 1e9);
    ro.on_record = [&](const ControlRecord& r) {
      Rec x;
      x.t_s = 1e-9 * static_cast<double>(r.t_ns);
      x.state = r.out.state;
      x.cause = r.out.failsafe.cause;
      x.active = r.out.failsafe.active;
      x.surge_n = r.out.wrench[0];
      x.sway_n = r.out.wrench[1];
      x.heave_n = r.out.wrench[2];
      for (double c : hal_->nodes().escCommands()) x.esc_max = std::max(x.esc_max, std::abs(c));
      x.true_depth_m = world_->truth().vehicle.p_world_m.z();
      x.deadline_misses = r.deadline_misses;
      recs_.push_back(x);
    };
    std::atomic<bool> stop{false};
    runLockstep(
        *service_, *clock_,
        [&](std::int64_t dt) {
          schedule(nowS());
          hal_->advance(dt);
          // What the ESCs apply, every tick (records stop when the controller is starved).
          double m = 0.0;
          for (double c : hal_->nodes().escCommands()) m = std::max(m, std::abs(c));
          esc_ticks_.emplace_back(nowS(), m);
        },
        ro, stop);
  }

  // The first record at or after t0 in state SAFE with `cause`.
  [[nodiscard]] std::optional<Rec> firstSafe(double t0_s, std::uint32_t cause) const {
    for (const Rec& r : recs_) {
      if (r.t_s >= t0_s && r.state == HomingState::kSafe && r.cause == cause) return r;
    }
    return std::nullopt;
  }
  // The largest ESC command applied in [t0, t1], sampled every tick.
  [[nodiscard]] double escMaxTicks(double t0_s, double t1_s) const {
    double m = 0.0;
    for (const auto& [t, c] : esc_ticks_) {
      if (t >= t0_s && t <= t1_s) m = std::max(m, c);
    }
    return m;
  }
  // The first tick at or after t0 from which the ESCs apply zero until t1 (-1 if none).
  [[nodiscard]] double escZeroFrom(double t0_s, double t1_s) const {
    double from = -1.0;
    for (const auto& [t, c] : esc_ticks_) {
      if (t < t0_s || t > t1_s) continue;
      if (c != 0.0) {
        from = -1.0;
      } else if (from < 0.0) {
        from = t;
      }
    }
    return from;
  }
  [[nodiscard]] std::size_t recordsIn(double t0_s, double t1_s) const {
    return static_cast<std::size_t>(std::count_if(
        recs_.begin(), recs_.end(), [&](const Rec& r) { return r.t_s >= t0_s && r.t_s < t1_s; }));
  }
  // The largest ESC command applied in [t0, t1].
  [[nodiscard]] double escMax(double t0_s, double t1_s) const {
    double m = 0.0;
    for (const Rec& r : recs_) {
      if (r.t_s >= t0_s && r.t_s <= t1_s) m = std::max(m, r.esc_max);
    }
    return m;
  }
  [[nodiscard]] bool everIn(HomingState s, double t0_s, double t1_s) const {
    return std::any_of(recs_.begin(), recs_.end(), [&](const Rec& r) {
      return r.t_s >= t0_s && r.t_s <= t1_s && r.state == s;
    });
  }
  [[nodiscard]] const Rec& at(double t_s) const {
    for (const Rec& r : recs_) {
      if (r.t_s >= t_s) return r;
    }
    return recs_.back();
  }

  // Before the fault the service was homing, thrusters running: the fault has work to undo.
  void expectHomingBeforeFault() {
    EXPECT_TRUE(everIn(HomingState::kHome, 0.0, kFaultS)) << "never reached HOME";
    EXPECT_FALSE(everIn(HomingState::kSafe, 1.0, kFaultS)) << "SAFE before the fault";
    EXPECT_GT(escMax(kFaultS - 2.0, kFaultS), 0.01) << "thrusters idle before the fault";
  }

  // SAFE with `cause` entered within [t_fault + delay, t_fault + delay + slack], the ESCs at
  // zero from kAtOnceS after that to `until_s`; returns the time SAFE was entered.
  double expectSafeStop(std::uint32_t cause, double delay_s, double until_s,
                        double slack_s = 0.15) {
    const std::optional<Rec> safe = firstSafe(kFaultS, cause);
    if (!safe) {
      ADD_FAILURE() << "never SAFE for " << control::reasonName(cause);
      return -1.0;
    }
    EXPECT_GE(safe->t_s, kFaultS + delay_s - 0.06) << control::reasonName(cause) << " too early";
    EXPECT_LE(safe->t_s, kFaultS + delay_s + slack_s) << control::reasonName(cause) << " too late";
    EXPECT_EQ(escMax(safe->t_s + kAtOnceS, until_s), 0.0)
        << "thrusters running in SAFE (" << control::reasonName(cause) << ")";
    return safe->t_s;
  }

  sim::SimConfig sim_config_;
  sim::SimNodesConfig nodes_;
  std::unique_ptr<sim::SimWorld> world_;
  std::unique_ptr<sim::SimTimeClock> clock_;
  std::unique_ptr<sim::SimHal> hal_;
  hal::mock::MockGpioInput kill_{0, false};
  hal::mock::MockGpioInput leak_{0, false};
  ServiceParams params_;
  ServiceIo io_;
  std::unique_ptr<HomingService> service_;
  std::vector<Rec> recs_;
  std::vector<std::pair<double, double>> esc_ticks_;  // (t_s, largest |ESC command|)
};

std::int64_t ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

// Kill switch pressed while docking: thrusters off at once, latched (released: still off).
TEST_F(FailsafeSim, KillSwitchMidDockingStopsTheThrustersAtOnce) {
  // 1.5 m farther out than the world's 4 m: from 4 m the dock (7.8 s) comes before the kill.
  build(0.0, {}, [](sim::SimConfig& c) { c.world.start.position_world_m.x() -= 1.5; });
  bool pressed = false;
  bool released = false;
  run(14.0, [&](double t) {
    if (!pressed && t >= kFaultS) {
      kill_.rawEdge(true, ns(t));
      pressed = true;
    }
    if (!released && t >= 11.0) {
      kill_.rawEdge(false, ns(t));
      released = true;
    }
  });
  expectHomingBeforeFault();
  EXPECT_FALSE(everIn(HomingState::kDocked, 0.0, kFaultS)) << "docked before the kill: no test";
  const double t = expectSafeStop(control::kReasonKillSwitch, 0.0, 14.0, 0.06);
  EXPECT_GT(t, 0.0);
  // The CAN thread zeroes them in its own period, not at the controller's next step (up to
  // 50 ms later): the ESCs apply zero within a few CAN periods of the edge.
  EXPECT_GT(escMaxTicks(kFaultS - 0.5, kFaultS), 0.0) << "not thrusting before the kill";
  const double zero_s = escZeroFrom(kFaultS, 14.0);
  ASSERT_GE(zero_s, kFaultS);
  std::printf("kill switch edge -> ESCs at zero after %.1f ms\n", 1e3 * (zero_s - kFaultS));
  EXPECT_LE(zero_s - kFaultS, 0.01);  // the mock line has no debounce; CAN runs at 1 kHz
  EXPECT_FALSE(everIn(HomingState::kHome, kFaultS + 0.06, 14.0)) << "the kill did not latch";
  EXPECT_FALSE(service_->thrusters().armed());
}

// Leak: SAFE, surfacing (thrust up), latched.
TEST_F(FailsafeSim, LeakSurfaces) {
  build();
  bool leaked = false;
  run(20.0, [&](double t) {
    if (!leaked && t >= kFaultS) {
      leak_.rawEdge(true, ns(t));
      leaked = true;
    }
  });
  expectHomingBeforeFault();
  const std::optional<Rec> safe = firstSafe(kFaultS, control::kReasonLeak);
  ASSERT_TRUE(safe) << "never SAFE on the leak";
  EXPECT_LE(safe->t_s, kFaultS + kAtOnceS);
  EXPECT_LT(at(kFaultS + 1.0).heave_n, 0.0) << "not thrusting up";
  const double depth_at_fault = at(kFaultS).true_depth_m;
  EXPECT_LT(recs_.back().true_depth_m, depth_at_fault - 0.3)
      << "from " << depth_at_fault << " m to " << recs_.back().true_depth_m << " m";
  EXPECT_FALSE(everIn(HomingState::kHome, safe->t_s, 20.0));
}

// IMU silent (the AHRS node dead): SAFE after imu_timeout_s (0.5 s), thrusters off; the IMU
// comes back at 12 s: still SAFE (sensor silence latches: a sensor that dropped out once is
// suspect until an operator clears it).
TEST_F(FailsafeSim, ImuSilentStopsAndLatches) {
  build();
  sim::SimNodeFaults f;
  run(15.0, [&](double t) {
    f.imu_silent = t >= kFaultS && t < 12.0;
    hal_->nodes().setFaults(f);
  });
  expectHomingBeforeFault();
  expectSafeStop(control::kReasonImuSilent, params_.controller.failsafe.imu_timeout_s, 15.0);
  EXPECT_FALSE(everIn(HomingState::kHome, kFaultS + 1.0, 15.0));
}

// IMU sending NaN attitude and infinite rates: each sample is refused (the Imu device counts
// them invalid), so the IMU reads as silent: SAFE after imu_timeout_s, no NaN reaches the
// thrusters (the simulator counts NaN commands).
TEST_F(FailsafeSim, ImuNonFiniteIsRefusedAndReadsAsSilent) {
  build();
  sim::SimNodeFaults f;
  run(12.0, [&](double t) {
    f.imu_non_finite = t >= kFaultS;
    hal_->nodes().setFaults(f);
  });
  expectHomingBeforeFault();
  expectSafeStop(control::kReasonImuSilent, params_.controller.failsafe.imu_timeout_s, 12.0);
  EXPECT_EQ(world_->counters().nan_commands, 0U);
}

// Depth sensor silent: SAFE after depth_timeout_s (1 s), thrusters off.
TEST_F(FailsafeSim, DepthSilentStops) {
  build();
  sim::SimNodeFaults f;
  run(12.0, [&](double t) {
    f.depth_silent = t >= kFaultS;
    hal_->nodes().setFaults(f);
  });
  expectHomingBeforeFault();
  expectSafeStop(control::kReasonDepthSilent, params_.controller.failsafe.depth_timeout_s, 12.0);
}

// ESCs unpowered (no esc.Status, no heartbeat): SAFE after esc_timeout_s (1 s): a thruster
// that does not report may not be doing what it is told.
TEST_F(FailsafeSim, EscNotAnsweringStops) {
  build();
  sim::SimNodeFaults f;
  run(12.0, [&](double t) {
    f.escs_silent = t >= kFaultS;
    hal_->nodes().setFaults(f);
  });
  expectHomingBeforeFault();
  const std::optional<Rec> safe = firstSafe(kFaultS, control::kReasonEscSilent);
  ASSERT_TRUE(safe) << "never SAFE on the silent ESCs";
  EXPECT_GE(safe->t_s, kFaultS + 1.0 - 0.15);  // the last status may be up to 0.1 s old
  EXPECT_LE(safe->t_s, kFaultS + 1.0 + 0.15);
  // What the service sends from then on is zero (the unpowered ESCs apply nothing anyway).
  for (std::int16_t c : service_->thrusters().lastCommand()) EXPECT_EQ(c, 0);
}

// Camera unplugged: no frames: SAFE after camera_timeout_s (1 s), the acquire errors
// counted; plugged back at 11 s: still SAFE (latched).
TEST_F(FailsafeSim, CameraUnpluggedStopsAndLatches) {
  build();
  run(14.0, [&](double t) { hal_->cameraDevice().setUnplugged(t >= kFaultS && t < 11.0); });
  expectHomingBeforeFault();
  // The camera's silence counts from the last frame before the fault (up to 50 ms earlier).
  expectSafeStop(control::kReasonCameraSilent, params_.controller.failsafe.camera_timeout_s, 14.0);
  EXPECT_GT(service_->stats().camera_errors, 0U);
  EXPECT_GT(hal_->cameraDevice().droppedUnplugged(), 0U);
}

// Camera frozen (the same image over and over, freshly stamped): the repeats are dropped and
// counted, so a frozen camera is a silent one: SAFE after camera_timeout_s — not homing on a
// picture of the past.
TEST_F(FailsafeSim, FrozenFramesAreDroppedAndReadAsSilent) {
  build();
  run(12.0, [&](double t) { hal_->cameraDevice().setFrozen(t >= kFaultS); });
  expectHomingBeforeFault();
  expectSafeStop(control::kReasonCameraSilent, params_.controller.failsafe.camera_timeout_s, 12.0);
  // 20 fps for 4 s, less the first frame of the freeze (new to the service).
  EXPECT_GE(service_->stats().frozen_frames, 70U);
}

// The same run without the frozen-frame check: the service keeps "seeing" the target and
// never goes SAFE — the check is what catches it.
TEST_F(FailsafeSim, FrozenFramesPassWithoutTheRepeatCheck) {
  build(2.0, [](ServiceParams& p) { p.vision.drop_repeated_frames = false; });
  run(12.0, [&](double t) { hal_->cameraDevice().setFrozen(t >= kFaultS); });
  expectHomingBeforeFault();
  EXPECT_FALSE(everIn(HomingState::kSafe, kFaultS, 12.0));
  EXPECT_EQ(service_->stats().frozen_frames, 0U);
}

// CAN bus-off at 8 s, back at 10 s: SAFE at once; the commands cannot reach the ESCs, whose
// own timeout (0.5 s) stops them; can_recovery_s (1 s) after the bus is back the failsafe
// clears, the search resumes and the vehicle homes again.
TEST_F(FailsafeSim, CanBusOffStopsAndRecovers) {
  build();
  run(25.0, [&](double t) {
    hal_->network().setVehicleBusState(t >= kFaultS && t < 10.0 ? hal::CanBusState::kBusOff
                                                                : hal::CanBusState::kErrorActive);
  });
  expectHomingBeforeFault();
  const std::optional<Rec> safe = firstSafe(kFaultS, control::kReasonCanBusOff);
  ASSERT_TRUE(safe) << "never SAFE on bus-off";
  EXPECT_LE(safe->t_s, kFaultS + kAtOnceS);
  EXPECT_EQ(escMax(kFaultS + 0.5 + kAtOnceS, 10.0), 0.0) << "the ESCs kept the last command";
  // Recovery: out of SAFE once the bus has been back 1 s, not before.
  const double back = 10.0 + params_.controller.failsafe.can_recovery_s;
  EXPECT_TRUE(everIn(HomingState::kSafe, back - 0.2, back - 0.1)) << "cleared too early";
  std::optional<double> left;
  for (const Rec& r : recs_) {
    if (r.t_s > 10.0 && r.state != HomingState::kSafe) {
      left = r.t_s;
      break;
    }
  }
  ASSERT_TRUE(left) << "never left SAFE after the bus came back";
  EXPECT_LE(*left, back + 0.15);
  EXPECT_TRUE(everIn(HomingState::kHome, *left, 25.0)) << "did not home again";
  EXPECT_GT(escMax(*left, 25.0), 0.01);
}

// Depth sensor stuck (it repeats its last reading): in still water at the set-point nothing
// can tell, so the fault is injected while the vehicle holds 1 m in SEARCH (no target in the
// world), and the search then steps its depth to 2 m at 10 s. The depth PID pushes down at
// its limit (40 N) and the reading does not move: SAFE with depth_stuck once the push has
// lasted depth_stuck_s (3 s), i.e. at ~10.2 + 3 s (the PID's rate limit takes ~0.2 s to pass
// half the limit), thrusters off from then on, latched to the end. The same run without the
// fault is the control: the vehicle reaches 2 m and nothing trips.
void stuckDepthWorld(ServiceParams& p) {
  p.controller.search.depths_m = {1.0, 2.0};
  p.controller.search.depth_step = control::DepthStep::kTimer;
  p.controller.search.step_period_s = 10.0;
}
void noTarget(sim::SimConfig& c) { c.world.placement.present_at_start = false; }

TEST_F(FailsafeSim, DepthStuckWhilePushingStopsAndLatches) {
  build(2.0, stuckDepthWorld, noTarget);
  sim::SimNodeFaults f;
  run(20.0, [&](double t) {
    f.depth_stuck = t >= kFaultS;
    hal_->nodes().setFaults(f);
  });
  EXPECT_FALSE(everIn(HomingState::kSafe, 0.0, 10.0)) << "SAFE before the depth step";
  EXPECT_GT(at(11.0).heave_n, 20.0) << "the depth step did not push down";
  const std::optional<Rec> safe = firstSafe(kFaultS, control::kReasonDepthStuck);
  ASSERT_TRUE(safe) << "never SAFE on the stuck depth sensor";
  std::printf("[depth_stuck] fault at %.1f s, depth step at 10 s, SAFE at %.2f s\n", kFaultS,
              safe->t_s);
  EXPECT_GE(safe->t_s, 10.0 + params_.controller.failsafe.depth_stuck_s);
  EXPECT_LE(safe->t_s, 10.0 + params_.controller.failsafe.depth_stuck_s + 0.5);
  EXPECT_EQ(escMax(safe->t_s + kAtOnceS, 20.0), 0.0) << "thrusters running in SAFE";
  EXPECT_EQ(recs_.back().state, HomingState::kSafe) << "depth_stuck did not latch";
  EXPECT_NE(recs_.back().active & control::kReasonDepthStuck, 0U);
}

TEST_F(FailsafeSim, DepthStepWithAWorkingSensorDoesNotTrip) {
  build(2.0, stuckDepthWorld, noTarget);
  run(20.0, [](double) {});
  EXPECT_FALSE(everIn(HomingState::kSafe, 1.0, 20.0));
  for (const Rec& r : recs_) ASSERT_EQ(r.active & control::kReasonDepthStuck, 0U) << r.t_s;
  EXPECT_GT(at(11.0).heave_n, 20.0) << "the depth step did not push down (no test)";
  EXPECT_NEAR(recs_.back().true_depth_m, 2.0, 0.15);
}

// Depth limit above the start depth (1 m): the vehicle ascends (not SAFE: the mission goes
// on) and stays within the limit's band afterwards. The depth controller's own limits may not
// be deeper than the failsafe's (refused by the configuration): the same 0.8 m, a 0.7 m
// search depth; the vehicle starts at 1 m, beyond all of them.
TEST_F(FailsafeSim, DepthLimitAscendsAndHolds) {
  build(2.0, [](ServiceParams& p) {
    p.controller.failsafe.max_depth_m = 0.8;
    p.controller.failsafe.depth_hysteresis_m = 0.2;
    p.controller.depth.max_depth_m = 0.8;
    p.controller.search.depths_m = {0.7};
  });
  run(25.0, [](double) {});
  EXPECT_FALSE(everIn(HomingState::kSafe, 1.0, 25.0));
  bool ascended = false;
  double worst = 0.0;
  for (const Rec& r : recs_) {
    ascended = ascended || ((r.active & control::kReasonDepthLimit) != 0 && r.heave_n < 0.0);
    if (r.t_s > 10.0) worst = std::max(worst, r.true_depth_m);
  }
  EXPECT_TRUE(ascended) << "never thrust up on the depth limit";
  EXPECT_LE(worst, 0.8 + 0.15) << "below the limit after the first 10 s";
}

// Mission time limit of 6 s: SAFE at 6 s, surfacing (the configured action).
TEST_F(FailsafeSim, MissionTimeLimitSurfaces) {
  build(2.0, [](ServiceParams& p) {
    p.controller.failsafe.mission_time_limit_s = 6.0;
    p.controller.failsafe.mission_time_action = control::SafeAction::kSurface;
  });
  run(16.0, [](double) {});
  const std::optional<Rec> safe = firstSafe(0.0, control::kReasonMissionTime);
  ASSERT_TRUE(safe) << "never SAFE on the mission time";
  EXPECT_NEAR(safe->t_s, 6.0, 0.1);
  EXPECT_LT(recs_.back().true_depth_m, at(6.0).true_depth_m - 0.3);
}

// ---- CPU starvation (issue 9): a thread that gets no CPU for 2 s while the world goes on --

constexpr double kStarveS = 2.0;

// Vision starved 2 s while homing: no frame is processed, the camera drops what its buffers
// cannot hold (counted: frames_missed), the estimate ages. After target.max_age_s (0.5 s) the
// controller no longer takes it as the target: it holds, heading and depth on the IMU and
// depth sensor, no surge or sway (nothing steers on the stale estimate), in HOME for
// target.lost_grace_s (2 s), as LOST would, which SAFE overtakes here. After
// camera_timeout_s (1 s) without a processed frame: SAFE (camera_silent), thrusters off,
// latched (latch_sensor_silence, the default) after vision is back.
TEST_F(FailsafeSim, VisionStarvedHoldsThenStopsAndLatches) {
  build();
  const double end_s = kFaultS + kStarveS;
  run(
      14.0, [](double) {},
      [&](ServiceThread th, double t) {
        return th == ServiceThread::kVision && t >= kFaultS && t < end_s;
      });
  expectHomingBeforeFault();
  const double max_age = params_.controller.target.max_age_s;
  const HomingState held = at(kFaultS + max_age + 0.1).state;
  EXPECT_TRUE(held == HomingState::kHome || held == HomingState::kLost) << stateName(held);
  const double t_safe = expectSafeStop(control::kReasonCameraSilent,
                                       params_.controller.failsafe.camera_timeout_s, 14.0);
  for (const Rec& r : recs_) {
    if (r.t_s < kFaultS + max_age + 0.06 || r.t_s > t_safe) continue;
    ASSERT_EQ(r.surge_n, 0.0) << "steering on a stale estimate at " << r.t_s;
    ASSERT_EQ(r.sway_n, 0.0) << "steering on a stale estimate at " << r.t_s;
  }
  EXPECT_EQ(recs_.back().state, HomingState::kSafe) << "camera_silent did not latch";
  EXPECT_GT(service_->stats().frames_missed, 10U) << "the starved frames were not counted";
  std::printf("[starve vision] SAFE (camera_silent) at %.2f s, %llu frames missed\n", t_safe,
              static_cast<unsigned long long>(service_->stats().frames_missed));
}

// Tracker starved 2 s, with latch_sensor_silence: false (the failsafe clears when its input
// is back): the observations pile up in the vision -> tracker ring (8) and the rest are
// dropped and counted; the estimate ages as above (held, no surge or sway, from 0.5 s; SAFE
// camera_silent at 1 s, thrusters off); when the tracker runs again the estimate is fresh, SAFE
// clears to SEARCH and the target is acquired again: HOME before the end.
TEST_F(FailsafeSim, TrackerStarvedStopsThenRecoversWhenNotLatched) {
  build(2.0, [](ServiceParams& p) { p.controller.failsafe.latch_sensor_silence = false; });
  const double end_s = kFaultS + kStarveS;
  run(
      20.0, [](double) {},
      [&](ServiceThread th, double t) {
        return th == ServiceThread::kTracker && t >= kFaultS && t < end_s;
      });
  expectHomingBeforeFault();
  const std::optional<Rec> safe = firstSafe(kFaultS, control::kReasonCameraSilent);
  for (const Rec& r : recs_) {
    if (r.t_s < kFaultS + params_.controller.target.max_age_s + 0.06 || !safe ||
        r.t_s > safe->t_s) {
      continue;
    }
    ASSERT_EQ(r.surge_n, 0.0) << "steering on a stale estimate at " << r.t_s;
    ASSERT_EQ(r.sway_n, 0.0) << "steering on a stale estimate at " << r.t_s;
  }
  ASSERT_TRUE(safe) << "never SAFE on the stale estimate";
  EXPECT_NEAR(safe->t_s, kFaultS + params_.controller.failsafe.camera_timeout_s, 0.15);
  EXPECT_EQ(escMax(safe->t_s + kAtOnceS, end_s), 0.0) << "thrusters running on a stale estimate";
  EXPECT_GT(service_->stats().observations_dropped, 0U) << "the starved handoff was not counted";
  EXPECT_FALSE(everIn(HomingState::kSafe, end_s + 0.5, 20.0)) << "did not recover";
  EXPECT_TRUE(everIn(HomingState::kHome, end_s, 20.0)) << "not homing again after the stall";
  std::printf("[starve tracker] SAFE at %.2f s, %llu observations dropped, HOME again at %.2f s\n",
              safe->t_s, static_cast<unsigned long long>(service_->stats().observations_dropped),
              [&] {
                for (const Rec& r : recs_) {
                  if (r.t_s > end_s && r.state == HomingState::kHome) return r.t_s;
                }
                return -1.0;
              }());
}

// Control starved 2 s (the CAN thread still runs): no controller step, no new demand. The
// CAN thread's Thrusters send zero once the last demand is older than their setpoint
// timeout (200 ms; counted in stale_setpoints), so the ESCs stop well before their own
// command timeout. When the controller runs again, its first step comes 40 periods late:
// SAFE (deadline_misses), thrusters off, latched.
TEST_F(FailsafeSim, ControlStarvedZeroesTheThrustersThenStopsAndLatches) {
  build();
  const double end_s = kFaultS + kStarveS;
  run(
      14.0, [](double) {},
      [&](ServiceThread th, double t) {
        return th == ServiceThread::kControl && t >= kFaultS && t < end_s;
      });
  expectHomingBeforeFault();
  EXPECT_EQ(recordsIn(kFaultS + 0.06, end_s), 0U) << "the controller ran while starved";
  const double timeout_s = 1e-9 * static_cast<double>(params_.can.thrusters.setpoint_timeout_ns);
  const double zero_from = escZeroFrom(kFaultS, end_s);
  ASSERT_GT(zero_from, 0.0) << "the ESCs never stopped while the controller was starved";
  EXPECT_LE(zero_from, kFaultS + timeout_s + 0.05) << "the ESCs ran on a stale demand";
  EXPECT_GT(service_->thrusters().counters().stale_setpoints, 0U);
  const std::optional<Rec> safe = firstSafe(end_s, control::kReasonDeadlineMisses);
  ASSERT_TRUE(safe) << "no deadline_misses after the stall";
  EXPECT_LE(safe->t_s, end_s + 0.06);
  EXPECT_EQ(escMaxTicks(zero_from, 14.0), 0.0) << "thrusters running after the stall";
  EXPECT_EQ(recs_.back().state, HomingState::kSafe) << "deadline_misses did not latch";
  // The schedule counted the stall once (one cycle started 40 periods late), and the records
  // (the telemetry's deadline_misses column) carry the count from then on, never before.
  EXPECT_EQ(recs_.front().deadline_misses, 0U);
  EXPECT_EQ(recs_.back().deadline_misses, 1U);
  std::printf("[starve control] ESCs at zero from %.3f s (%llu stale setpoints), SAFE at %.2f s\n",
              zero_from,
              static_cast<unsigned long long>(service_->thrusters().counters().stale_setpoints),
              safe->t_s);
}

// Control and CAN starved 2 s (the whole process, say): no RawCommand reaches the bus at
// all, so nothing on our side can stop the thrusters. The simulated ESCs' own command
// timeout (500 ms, as a DroneCAN ESC's) does: they stop and count it. When the process runs
// again the controller's first step is late by 40 periods: SAFE, latched.
TEST_F(FailsafeSim, ProcessStarvedTheEscsOwnTimeoutStopsThem) {
  build();
  const double end_s = kFaultS + kStarveS;
  run(
      14.0, [](double) {},
      [&](ServiceThread th, double t) {
        return (th == ServiceThread::kControl || th == ServiceThread::kCan) && t >= kFaultS &&
               t < end_s;
      });
  expectHomingBeforeFault();
  const double esc_timeout_s = 1e-9 * static_cast<double>(nodes_.esc_command_timeout_ns);
  const double zero_from = escZeroFrom(kFaultS, end_s);
  ASSERT_GT(zero_from, 0.0) << "the ESCs kept running without commands";
  EXPECT_GE(zero_from, kFaultS + esc_timeout_s - 0.06) << "stopped before their own timeout?";
  EXPECT_LE(zero_from, kFaultS + esc_timeout_s + 0.06);
  EXPECT_GT(hal_->nodes().counters().esc_timeouts, 0U);
  EXPECT_TRUE(everIn(HomingState::kSafe, end_s, end_s + 0.1)) << "not SAFE after the stall";
  EXPECT_NE(at(end_s + 0.05).active & control::kReasonDeadlineMisses, 0U);
  EXPECT_EQ(escMaxTicks(zero_from, 14.0), 0.0) << "thrusters running after the stall";
  EXPECT_EQ(recs_.back().state, HomingState::kSafe);
  std::printf("[starve control+can] ESCs at zero from %.3f s (%llu ESC timeouts)\n", zero_from,
              static_cast<unsigned long long>(hal_->nodes().counters().esc_timeouts));
}

}  // namespace
}  // namespace ssl::auv_homing
