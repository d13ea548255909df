// Tests of the simulator's YAML loaders: the shipped files, and the ways a file can be wrong.
#include "sim_io/sim_yaml.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace ssl::sim_io {
namespace {

using sim::DepthParams;
using sim::DistractorKind;
using sim::SimConfig;
using sim::SimWorld;
using sim::TargetEventKind;
using sim::VehicleConfig;
using sim::WorldConfig;

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kConfigDir = SSL_SOURCE_DIR "/sim/config";

TEST(SimYaml, ShippedStarbugFileLoads) {
  const Result<VehicleConfig> v = loadVehicleYaml(kConfigDir + "/starbug.yaml");
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->vehicle.name, "starbug-like");
  EXPECT_DOUBLE_EQ(v->vehicle.body.mass_kg, 26.0);
  EXPECT_DOUBLE_EQ(v->vehicle.body.added_mass[2], 30.0);
  ASSERT_EQ(v->vehicle.thrusters.size(), 5U);
  EXPECT_EQ(v->vehicle.thrusters[4].name, "sway");
  EXPECT_TRUE(v->vehicle.thrusters[1].position_m.isApprox(Eigen::Vector3d(-0.45, 0.18, 0.0)));
  EXPECT_NEAR(v->imu.gyro_noise_rad_s, 0.17 * kDeg, 1e-12);  // degrees in the file
  EXPECT_DOUBLE_EQ(v->depth.rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(v->collision.travel_m, 0.03);
  EXPECT_EQ(v->camera.intrinsics.width, 640);
  EXPECT_DOUBLE_EQ(v->camera.intrinsics.cx, 319.5);
  EXPECT_EQ(v->camera.supersample, 2);
  // 1.5 N positively buoyant, as the file says.
  const double b_minus_w = (v->vehicle.body.displaced_volume_m3 * 1000.0 - 26.0) * 9.81;
  EXPECT_NEAR(b_minus_w, 1.5, 0.01);
}

TEST(SimYaml, ShippedTankFileLoadsAndRuns) {
  const Result<SimConfig> c =
      loadSimConfig(kConfigDir + "/starbug.yaml", kConfigDir + "/tank.yaml");
  ASSERT_TRUE(c.ok()) << c.error().message;
  const WorldConfig& w = c->world;
  EXPECT_EQ(w.step_ns, 2'000'000);
  EXPECT_NEAR(w.start.heading_rad, std::numbers::pi, 1e-12);
  EXPECT_TRUE(w.placement.pose.position_world_m.isApprox(Eigen::Vector3d(9.5, 0.0, 1.0)));
  EXPECT_NEAR(w.placement.sway.rotation_rad, 2.0 * kDeg, 1e-12);
  ASSERT_EQ(w.placement.schedule.size(), 2U);
  EXPECT_EQ(w.placement.schedule[0].kind, TargetEventKind::kRemove);
  EXPECT_DOUBLE_EQ(w.placement.schedule[1].t_s, 225.0);
  EXPECT_EQ(w.target.patterns.size(), 3U);
  Result<SimWorld> world = SimWorld::create(*c, 1);
  ASSERT_TRUE(world.ok()) << world.error().message;
  world->step(1'000'000'000);
  EXPECT_EQ(world->counters().frames, 20U);
}

// Every field on its own line (the line numbers below refer to this).
const std::string kVehicle =
    "name: v\n"                                       // 1
    "body:\n"                                         // 2
    "  mass_kg: 25\n"                                 // 3
    "  inertia_kg_m2: [0.5, 2.5, 2.6]\n"              // 4
    "  added_mass: [2, 20, 22, 0.1, 1.8, 1.7]\n"      // 5
    "  linear_damping: [5, 20, 20, 0.5, 3, 2]\n"      // 6
    "  quadratic_damping: [20, 80, 80, 0.5, 6, 4]\n"  // 7
    "  displaced_volume_m3: 0.025\n"                  // 8
    "  centre_of_buoyancy_m: [0, 0, -0.03]\n"         // 9
    "  hull_height_m: 0.3\n"                          // 10
    "thrusters:\n"                                    // 11
    "  - name: a\n"                                   // 12
    "    position_m: [-0.5, -0.2, 0]\n"               // 13
    "    direction: [1, 0, 0]\n"                      // 14
    "    max_forward_n: 15\n"                         // 15
    "    max_reverse_n: 10\n"                         // 16
    "    time_constant_s: 0.1\n"                      // 17
    "imu:\n"                                          // 18
    "  rate_hz: 100\n"                                // 19
    "camera:\n"                                       // 20
    "  fps: 20\n";                                    // 21

std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  std::string s = text;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::string vehicleError(const std::string& text) {
  const Result<VehicleConfig> r = parseVehicleYaml(text, "v.yaml");
  return r.ok() ? "(loaded)" : r.error().message;
}

TEST(SimYaml, MinimalVehicleLoadsWithDefaults) {
  const Result<VehicleConfig> v = parseVehicleYaml(kVehicle, "v.yaml");
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_DOUBLE_EQ(v->depth.rate_hz, DepthParams{}.rate_hz);
  EXPECT_EQ(v->camera.intrinsics.width, 640);
}

TEST(SimYaml, VehicleErrorsNameFileLineAndField) {
  EXPECT_EQ(vehicleError(replaced(kVehicle, "mass_kg: 25", "mass_kg: -1")),
            "v.yaml:3: body.mass_kg: must be > 0, got -1");
  EXPECT_EQ(vehicleError(replaced(kVehicle, "  hull_height_m: 0.3\n", "")),
            "v.yaml:3: body.hull_height_m: missing required field");
  EXPECT_EQ(vehicleError(replaced(kVehicle, "[5, 20, 20, 0.5, 3, 2]", "[5, 20, 20]")),
            "v.yaml:6: body.linear_damping: expected a list of 6 numbers, got 3 elements");
  EXPECT_EQ(
      vehicleError(replaced(kVehicle, "  rate_hz: 100\n", "  rate_hz: 100\n  rate: 5\n")),
      "v.yaml:20: imu.rate: unknown key (expected one of: rate_hz, attitude_noise_deg, "
      "heading_noise_deg, heading_bias_sigma_deg, gyro_noise_deg_s, gyro_bias_sigma_deg_s, "
      "gyro_bias_walk_deg_s_sqrt_s, gyro_bias_deg_s, accel_noise_m_s2, accel_bias_sigma_m_s2)");
  // Found by the validator after parsing, reported at the field's line.
  EXPECT_EQ(vehicleError(replaced(kVehicle, "direction: [1, 0, 0]", "direction: [0, 0, 0]")),
            "v.yaml:14: thrusters[0].direction: must be a finite, non-zero vector");
  EXPECT_EQ(vehicleError(replaced(kVehicle, "fps: 20", "fps: abc")),
            "v.yaml:21: camera.fps: expected a finite number, got 'abc'");
  const std::string no_thrusters =
      kVehicle.substr(0, kVehicle.find("thrusters:")) + "thrusters: []\n";
  EXPECT_EQ(vehicleError(no_thrusters),
            "v.yaml:11: thrusters: expected a list of thrusters, got an empty list");
  EXPECT_EQ(vehicleError("body: [1, 2\n"),
            "v.yaml:2: YAML syntax error: end of sequence flow not found");
}

const std::string kWorld =
    "step_ms: 2\n"                                                         // 1
    "target:\n"                                                            // 2
    "  position_m: [5, 0, 1]\n"                                            // 3
    "  heading_deg: 90\n"                                                  // 4
    "schedule:\n"                                                          // 5
    "  - {t_s: 10, action: remove}\n"                                      // 6
    "  - {t_s: 20, action: replace}\n"                                     // 7
    "  - {t_s: 30, action: move, by_m: [-0.5, 0, 0], duration_s: 2}\n"     // 8
    "  - t_s: 40\n"                                                        // 9
    "    action: move\n"                                                   // 10
    "    to: {position_m: [6, 1, 1], heading_deg: 45}\n"                   // 11
    "distractors:\n"                                                       // 12
    "  - {kind: single_circle, position_m: [4, 2, 1], radius_m: 0.08}\n";  // 13

std::string worldError(const std::string& text, const std::string& base_dir = "") {
  const Result<WorldConfig> r = parseWorldYaml(text, "w.yaml", base_dir);
  return r.ok() ? "(loaded)" : r.error().message;
}

TEST(SimYaml, WorldScheduleAndDistractorsLoad) {
  const Result<WorldConfig> w = parseWorldYaml(kWorld, "w.yaml", "");
  ASSERT_TRUE(w.ok()) << w.error().message;
  EXPECT_NEAR(w->placement.pose.heading_rad, std::numbers::pi / 2.0, 1e-12);
  ASSERT_EQ(w->placement.schedule.size(), 4U);
  EXPECT_EQ(w->placement.schedule[2].kind, TargetEventKind::kMove);
  EXPECT_TRUE(w->placement.schedule[2].by_m.isApprox(Eigen::Vector3d(-0.5, 0, 0)));
  EXPECT_DOUBLE_EQ(w->placement.schedule[2].duration_s, 2.0);
  ASSERT_TRUE(w->placement.schedule[3].move_to);
  EXPECT_NEAR(w->placement.schedule[3].to.heading_rad, std::numbers::pi / 4.0, 1e-12);
  ASSERT_EQ(w->distractors.size(), 1U);
  EXPECT_EQ(w->distractors[0].kind, DistractorKind::kSingleCircle);
  EXPECT_DOUBLE_EQ(w->distractors[0].radius_m, 0.08);
}

TEST(SimYaml, WorldErrorsNameFileLineAndField) {
  EXPECT_EQ(worldError(replaced(kWorld, "action: replace", "action: hide")),
            "w.yaml:7: schedule[1].action: must be 'remove', 'replace' or 'move', got 'hide'");
  EXPECT_EQ(worldError(replaced(kWorld, "{t_s: 20, action: replace}", "{t_s: 5, action: replace}")),
            "w.yaml:7: schedule[1].t_s: events must be in time order (5 after 10)");
  EXPECT_EQ(worldError(replaced(kWorld, "action: move, by_m: [-0.5, 0, 0],", "action: move,")),
            "w.yaml:8: schedule[2]: 'move' needs exactly one of by_m and to");
  EXPECT_EQ(worldError(replaced(kWorld, "  position_m: [5, 0, 1]\n", "")),
            "w.yaml:3: target.position_m: missing required field");  // the map's first line
  EXPECT_EQ(worldError(replaced(kWorld, "step_ms: 2", "step_ms: 50")),
            "w.yaml:1: step_ms: must be in [0.1, 20], got 50");
  EXPECT_EQ(worldError(replaced(kWorld, "kind: single_circle", "kind: square")),
            "w.yaml:13: distractors[0].kind: must be 'single_circle' or 'ring_texture', got "
            "'square'");
  EXPECT_EQ(
      worldError(replaced(kWorld, "  heading_deg: 90\n", "  heading_deg: 90\n  geometry: a4\n")),
      "w.yaml:5: target.geometry: must be 'a3-default' or 'a1-long-range', got 'a4'");
}

TEST(SimYaml, TargetFileAndBackgroundAreResolvedAgainstTheWorldFile) {
  const std::string with_file =
      replaced(kWorld, "  heading_deg: 90\n",
               "  heading_deg: 90\n  geometry_file: ../../data/targets/a1-long-range.yaml\n");
  const Result<WorldConfig> w = parseWorldYaml(with_file, "w.yaml", kConfigDir);
  ASSERT_TRUE(w.ok()) << w.error().message;
  EXPECT_NEAR(w->target.largePattern()->radius_m, 0.2, 1e-12);
  // A missing file is reported at its line with the loader's own message.
  const std::string missing = worldError(
      replaced(kWorld, "  heading_deg: 90\n", "  heading_deg: 90\n  geometry_file: nope.yaml\n"),
      kConfigDir);
  EXPECT_EQ(
      missing.rfind("w.yaml:5: target.geometry_file: " + kConfigDir + "/nope.yaml: cannot open", 0),
      0U)
      << missing;
  const std::string no_image = worldError(kWorld + "background_image: nope.png\n", kConfigDir);
  EXPECT_EQ(no_image.rfind("w.yaml:14: background_image: ", 0), 0U) << no_image;
}

// The vehicle's own lens and gyro bias (sim/config/starbug.yaml has neither).
TEST(SimYaml, TheVehiclesLensAndGyroBiasLoad) {
  const Result<VehicleConfig> v = parseVehicleYaml(
      replaced(kVehicle, "  rate_hz: 100\n", "  rate_hz: 100\n  gyro_bias_deg_s: [0, 0, 0.5]\n") +
          "  distortion: [-0.1, 0.02, 0.001, 0, 0]\n",
      "v.yaml");
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_NEAR(v->imu.gyro_bias_rad_s.z(), 0.5 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(v->camera.distortion[0], -0.1);
  EXPECT_DOUBLE_EQ(v->camera.distortion[2], 0.001);
  EXPECT_EQ(vehicleError(kVehicle + "  distortion: [0.1, 0.2]\n"),
            "v.yaml:22: camera.distortion: expected plumb_bob's 5 coefficients [k1, k2, p1, p2, "
            "k3] (or 4), got 2");
}

// A world's vehicle_errors (issue 16's model mismatch), in the file's units.
TEST(SimYaml, WorldVehicleErrorsLoadInTheFilesUnits) {
  const Result<WorldConfig> w = parseWorldYaml(kWorld +
                                                   "vehicle_errors:\n"                   // 14
                                                   "  focal_scale: 1.03\n"               // 15
                                                   "  principal_point_px: [5, -4]\n"     // 16
                                                   "  distortion: [-0.1, 0, 0, 0, 0]\n"  // 17
                                                   "  mount_deg: [2, 0, -1]\n"           // 18
                                                   "  thrust_gain: [1.2, 0.5]\n"         // 19
                                                   "  gyro_bias_deg_s: [0, 0, 0.5]\n",   // 20
                                               "w.yaml", "");
  ASSERT_TRUE(w.ok()) << w.error().message;
  const sim::VehicleErrors& e = w->vehicle_errors;
  EXPECT_DOUBLE_EQ(e.focal_scale, 1.03);
  EXPECT_TRUE(e.principal_point_px.isApprox(Eigen::Vector2d(5, -4)));
  ASSERT_TRUE(e.distortion.has_value());
  EXPECT_DOUBLE_EQ((*e.distortion)[0], -0.1);
  EXPECT_NEAR(e.mount_rad.x(), 2.0 * kDeg, 1e-15);
  EXPECT_NEAR(e.mount_rad.z(), -1.0 * kDeg, 1e-15);
  ASSERT_EQ(e.thrust_gain.size(), 2U);
  EXPECT_DOUBLE_EQ(e.thrust_gain[1], 0.5);
  EXPECT_NEAR(e.gyro_bias_rad_s.z(), 0.5 * kDeg, 1e-15);
  EXPECT_EQ(worldError(kWorld + "vehicle_errors:\n  focal_scale: 3\n"),
            "w.yaml:15: vehicle_errors.focal_scale: must be in [0.5, 2], got 3");
  EXPECT_EQ(worldError(kWorld + "vehicle_errors:\n  thrust_gain: [1, 0]\n"),
            "w.yaml:15: vehicle_errors.thrust_gain[1]: must be in [0.01, 2], got 0");
  EXPECT_EQ(worldError(kWorld + "vehicle_errors:\n  focal: 1\n")
                .rfind("w.yaml:15: vehicle_errors.focal: unknown key", 0),
            0U);
}

// The thrust gains are checked against the vehicle's thrusters, naming the world file.
TEST(SimYaml, WorldVehicleErrorsAreCheckedAgainstTheVehicle) {
  const std::string world = SSL_BINARY_DIR "/sim_yaml_test_errors_world.yaml";
  {
    FILE* f = std::fopen(world.c_str(), "w");
    ASSERT_NE(f, nullptr);
    const std::string text = kWorld + "vehicle_errors: {thrust_gain: [1.0, 0.5]}\n";
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  const Result<SimConfig> c = loadSimConfig(kConfigDir + "/starbug.yaml", world);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().message, world +
                                   ": world.vehicle_errors.thrust_gain: 2 entries, the "
                                   "vehicle has 5 thrusters");
}

TEST(SimYaml, CrossFileChecksNameTheWorldFile) {
  // A 20 ms step is too coarse for the IMU's 100 Hz.
  const std::string world = SSL_BINARY_DIR "/sim_yaml_test_world.yaml";
  {
    FILE* f = std::fopen(world.c_str(), "w");
    ASSERT_NE(f, nullptr);
    const std::string text = replaced(kWorld, "step_ms: 2", "step_ms: 20");
    std::fputs(text.c_str(), f);
    std::fclose(f);
  }
  const Result<SimConfig> c = loadSimConfig(kConfigDir + "/starbug.yaml", world);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(
      c.error().message,
      world + ": vehicle.imu.rate_hz: the period must be >= the integration step (20000000 ns)");
}

}  // namespace
}  // namespace ssl::sim_io
