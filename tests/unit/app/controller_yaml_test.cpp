// Tests of the controller YAML loader: the shipped example, thruster geometry, every way a
// file can be wrong (with its line).
#include "config/controller_yaml.hpp"

#include <gtest/gtest.h>

#include <string>

#include "vehicle_fixture.hpp"

namespace ssl::config {
namespace {

using control::ControllerConfig;

void expectSamePid(const control::PidConfig& a, const control::PidConfig& b, const char* what) {
  EXPECT_EQ(a.kp, b.kp) << what;
  EXPECT_EQ(a.ki, b.ki) << what;
  EXPECT_EQ(a.kd, b.kd) << what;
  EXPECT_EQ(a.output_min, b.output_min) << what;
  EXPECT_EQ(a.output_max, b.output_max) << what;
  EXPECT_EQ(a.rate_limit_per_s, b.rate_limit_per_s) << what;
  EXPECT_EQ(a.derivative_filter_s, b.derivative_filter_s) << what;
  EXPECT_EQ(a.anti_windup, b.anti_windup) << what;
  EXPECT_EQ(a.integral_limit, b.integral_limit) << what;
  EXPECT_EQ(a.integral_zone, b.integral_zone) << what;
  EXPECT_EQ(a.wrap_angle, b.wrap_angle) << what;
}

// The example file is the closed-loop tests' configuration, so what the tests prove holds
// for it.
TEST(ControllerYaml, ExampleEqualsTheTestedConfiguration) {
  const auto r = loadControllerYaml(SSL_SOURCE_DIR "/data/config/controller-example.yaml");
  ASSERT_TRUE(r.ok()) << r.error().message;
  const ControllerConfig want = control::test::testConfig();
  const ControllerConfig& got = *r;
  EXPECT_EQ(got.period_s, want.period_s);
  EXPECT_EQ(got.search.depths_m, want.search.depths_m);
  EXPECT_EQ(got.search.yaw_rate_rad_s, want.search.yaw_rate_rad_s);
  EXPECT_EQ(got.align.tolerance_rad, want.align.tolerance_rad);
  EXPECT_EQ(got.home.standoff_m, want.home.standoff_m);
  EXPECT_EQ(got.home.dock_min_surge_n, want.home.dock_min_surge_n);
  EXPECT_EQ(got.docked.collision_threshold_adc, 300);
  EXPECT_EQ(got.docked.action, want.docked.action);
  EXPECT_EQ(got.target.lost_grace_s, want.target.lost_grace_s);
  EXPECT_EQ(got.search.pattern, want.search.pattern);
  EXPECT_EQ(got.search.spins_per_stop, want.search.spins_per_stop);
  EXPECT_EQ(got.search.leg_s, want.search.leg_s);
  EXPECT_EQ(got.search.transit_surge_n, want.search.transit_surge_n);
  EXPECT_EQ(got.search.max_legs, want.search.max_legs);
  EXPECT_EQ(got.search.give_up_s, want.search.give_up_s);
  EXPECT_EQ(got.home.dock_final_range_m, want.home.dock_final_range_m);
  EXPECT_EQ(got.home.dock_contact_speed_m_s, want.home.dock_contact_speed_m_s);
  EXPECT_EQ(got.home.dock_speed_gain_n_per_m, want.home.dock_speed_gain_n_per_m);
  EXPECT_EQ(got.home.dock_current_gain_n_per_m, want.home.dock_current_gain_n_per_m);
  EXPECT_EQ(got.home.axis_sigma_rad, want.home.axis_sigma_rad);
  EXPECT_EQ(got.home.axis_ki_n_per_m_s, want.home.axis_ki_n_per_m_s);
  EXPECT_EQ(got.home.axis_in_dock, want.home.axis_in_dock);
  EXPECT_EQ(got.docked.press_surge_n, want.docked.press_surge_n);
  EXPECT_EQ(got.docked.square_to_board, want.docked.square_to_board);
  EXPECT_EQ(got.docked.contact_loss_s, want.docked.contact_loss_s);
  EXPECT_EQ(got.lost.timeout_s, want.lost.timeout_s);
  EXPECT_EQ(got.home.dock_blind_use_current, want.home.dock_blind_use_current);
  EXPECT_EQ(got.lost.return_range_m, want.lost.return_range_m);
  EXPECT_EQ(got.lost.return_speed_m_s, want.lost.return_speed_m_s);
  EXPECT_EQ(got.lost.return_gain_per_s, want.lost.return_gain_per_s);
  EXPECT_EQ(got.lost.max_position_sigma_m, want.lost.max_position_sigma_m);
  EXPECT_EQ(got.search.hold_position, want.search.hold_position);
  EXPECT_EQ(got.search.hold_gain_per_s, want.search.hold_gain_per_s);
  EXPECT_EQ(got.search.hold_speed_m_s, want.search.hold_speed_m_s);
  EXPECT_EQ(got.current.enabled, want.current.enabled);
  EXPECT_EQ(got.current.surge_mass_kg, want.current.surge_mass_kg);
  EXPECT_EQ(got.current.sway_mass_kg, want.current.sway_mass_kg);
  EXPECT_EQ(got.current.surge_linear_damping, want.current.surge_linear_damping);
  EXPECT_EQ(got.current.sway_linear_damping, want.current.sway_linear_damping);
  EXPECT_EQ(got.current.surge_quadratic_damping, want.current.surge_quadratic_damping);
  EXPECT_EQ(got.current.sway_quadratic_damping, want.current.sway_quadratic_damping);
  EXPECT_EQ(got.current.current_walk_m_s_sqrt_s, want.current.current_walk_m_s_sqrt_s);
  EXPECT_EQ(got.current.model_walk_m_s_sqrt_s, want.current.model_walk_m_s_sqrt_s);
  EXPECT_EQ(got.current.position_sigma_m, want.current.position_sigma_m);
  EXPECT_EQ(got.current.position_sigma_per_m, want.current.position_sigma_per_m);
  EXPECT_EQ(got.current.initial_sigma_m_s, want.current.initial_sigma_m_s);
  EXPECT_EQ(got.current.max_current_m_s, want.current.max_current_m_s);
  EXPECT_EQ(got.current.use_below_sigma_m_s, want.current.use_below_sigma_m_s);
  EXPECT_EQ(got.failsafe.imu_timeout_s, want.failsafe.imu_timeout_s);
  EXPECT_EQ(got.failsafe.sensor_silent_action, want.failsafe.sensor_silent_action);
  EXPECT_EQ(got.failsafe.abort_action, want.failsafe.abort_action);
  expectSamePid(got.yaw_pid, want.yaw_pid, "yaw");
  expectSamePid(got.depth_pid, want.depth_pid, "depth");
  expectSamePid(got.surge_pid, want.surge_pid, "surge");
  expectSamePid(got.sway_pid, want.sway_pid, "sway");
  EXPECT_EQ(got.allocation.thruster_count, 6);
  EXPECT_LT((got.allocation.matrix - want.allocation.matrix).cwiseAbs().maxCoeff(), 1e-12)
      << got.allocation.matrix << "\nvs\n"
      << want.allocation.matrix;
  EXPECT_EQ(got.allocation.axis_priority, want.allocation.axis_priority);
}

const char* kMinimal = R"(allocation:
  thrusters:
    - {wrench: [25, 0, 0, 0, 0, 5]}
    - {wrench: [25, 0, 0, 0, 0, -5]}
    - {wrench: [0, 25, 0, 0, 0, 0]}
    - {wrench: [0, 0, 25, 0, 0, 0]}
)";

TEST(ControllerYaml, OnlyTheAllocationIsRequiredAndWrenchesAreTakenAsGiven) {
  const auto r = parseControllerYaml(kMinimal, "c.yaml");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->allocation.thruster_count, 4);
  EXPECT_EQ(r->allocation.matrix(5, 1), -5.0);
  EXPECT_EQ(r->period_s, ControllerConfig{}.period_s);  // defaults kept
  EXPECT_EQ(r->yaw_pid.kp, ControllerConfig{}.yaw_pid.kp);
}

std::string errorOf(const std::string& text) {
  const auto r = parseControllerYaml(text, "c.yaml");
  return r.ok() ? "(accepted)" : r.error().message;
}

TEST(ControllerYaml, ErrorsNameFileLineAndField) {
  EXPECT_EQ(errorOf(""), "c.yaml:1: document: empty (the allocation is required)");
  EXPECT_EQ(errorOf("period_s: 0.05\n"), "c.yaml:1: allocation: missing required field");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "perod_s: 1\n")
                .rfind("c.yaml:7: perod_s: unknown key (expected one of: period_s, ", 0),
            0U);
  EXPECT_EQ(errorOf(std::string(kMinimal) + "search:\n  depths_m: [1.0, deep]\n"),
            "c.yaml:8: search.depths_m[1]: expected a finite number, got 'deep'");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "search:\n  depth_step: sometimes\n"),
            "c.yaml:8: search.depth_step: expected one of full_turn, timer, got 'sometimes'");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "yaw_pid:\n  wrap_angle: maybe\n"),
            "c.yaml:8: yaw_pid.wrap_angle: expected true or false, got 'maybe'");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "docked: {collision_threshold_adc: 3.5}\n"),
            "c.yaml:7: docked.collision_threshold_adc: expected an integer, got '3.5'");
  // validate()'s messages land on the line of the field they name.
  EXPECT_EQ(errorOf(std::string(kMinimal) + "search:\n  depths_m: [1.0,\n    15.0]\n"),
            "c.yaml:9: search.depths_m[1]: must be within 0.3..10 "
            "(depth.min_depth_m..depth.max_depth_m), got 15");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "surge_pid:\n  kp: -2\n"),
            "c.yaml:8: surge_pid.kp: must be finite and >= 0, got -2");
  // The current observer's model (its own section, validated by CurrentObserverConfig).
  EXPECT_EQ(errorOf(std::string(kMinimal) + "current:\n  enabled: true\n  sway_mass_kg: 0\n"),
            "c.yaml:9: current.sway_mass_kg: must be finite and > 0, got 0");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "lost: {return_speed_m_s: -0.1}\n"),
            "c.yaml:7: lost.return_speed_m_s: must be finite and >= 0, got -0.1");
  EXPECT_EQ(errorOf("allocation:\n  thrusters:\n    - {wrench: [25, 0, 0, 0, 0]}\n"),
            "c.yaml:3: allocation.thrusters[0].wrench: expected a list of 6 numbers, got 5 "
            "elements");
  EXPECT_EQ(errorOf("allocation:\n  thrusters:\n    - {position_m: [0, 0, 0], direction: [0, "
                    "0, 0], max_thrust_n: 5}\n"),
            "c.yaml:3: allocation.thrusters[0].direction: must not be zero");
  EXPECT_EQ(errorOf("allocation:\n  thrusters:\n    - {position_m: [0, 0, 0], max_thrust_n: 5}\n"),
            "c.yaml:3: allocation.thrusters[0].direction: missing required field");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "  weights: [1, 1]\n"),
            "c.yaml:7: allocation.weights: expected a list of 4 numbers, got 2 elements");
  // The stuck-depth watch's fields, each at its line.
  EXPECT_EQ(errorOf(std::string(kMinimal) + "failsafe:\n  depth_stuck_s: -1\n"),
            "c.yaml:8: failsafe.depth_stuck_s: must be finite and >= 0, got -1");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "failsafe:\n  depth_stuck_s: 3\n"
                                            "  depth_stuck_epsilon_m: 0\n"),
            "c.yaml:9: failsafe.depth_stuck_epsilon_m: must be finite and > 0, got 0");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "failsafe:\n  depth_stuck_min_demand: 1.5\n"),
            "c.yaml:8: failsafe.depth_stuck_min_demand: must be in (0, 1] (a fraction of the "
            "heave limit), got 1.5");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "failsafe:\n  max_missed_deadlines: 2.5\n"),
            "c.yaml:8: failsafe.max_missed_deadlines: expected an integer, got '2.5'");
  EXPECT_EQ(errorOf(std::string(kMinimal) + "failsafe:\n  max_missed_deadlines: -3\n"),
            "c.yaml:8: failsafe.max_missed_deadlines: must be >= 0 (0: not watched), got -3");
  // Thrusters that cannot yaw: refused by validate(), placed at the allocation.
  EXPECT_EQ(errorOf("allocation:\n  thrusters:\n    - {wrench: [25, 0, 0, 0, 0, 0]}\n    - "
                    "{wrench: [0, 0, 25, 0, 0, 0]}\n"),
            "c.yaml:1: allocation.matrix: the thrusters cannot command yaw on its own (homing "
            "needs surge, heave and yaw)");
}

TEST(ControllerYaml, MissingFileNamesIt) {
  const auto r = loadControllerYaml("/nonexistent/c.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("/nonexistent/c.yaml: ", 0), 0U) << r.error().message;
}

}  // namespace
}  // namespace ssl::config
