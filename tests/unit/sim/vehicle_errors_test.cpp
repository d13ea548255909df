// Tests of VehicleErrors: a world's vehicle that differs from its file (issue 16's model mismatch).
#include "sim/vehicle_errors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/imu_sensor.hpp"
#include "sim/sim_world.hpp"
#include "test_vehicles.hpp"

namespace ssl::sim {
namespace {

using testing::testConfig;

constexpr double kDeg = std::numbers::pi / 180.0;

TEST(VehicleErrors, TheDefaultsChangeNothing) {
  const SimConfig c = testConfig(3.0);
  EXPECT_FALSE(c.world.vehicle_errors.any());
  const VehicleConfig v = withVehicleErrors(c.vehicle, VehicleErrors{});
  EXPECT_DOUBLE_EQ(v.camera.intrinsics.fx, c.vehicle.camera.intrinsics.fx);
  EXPECT_DOUBLE_EQ(v.vehicle.thrusters[0].max_forward_n,
                   c.vehicle.vehicle.thrusters[0].max_forward_n);
  EXPECT_TRUE(v.imu.gyro_bias_rad_s.isZero());
}

TEST(VehicleErrors, EachErrorChangesWhatItNames) {
  const SimConfig c = testConfig(3.0);
  VehicleErrors e;
  e.focal_scale = 1.03;
  e.principal_point_px = Eigen::Vector2d(4.0, -5.0);
  e.distortion = std::array<double, 5>{-0.1, 0.01, 0.0, 0.0, 0.0};
  e.mount_rad = Eigen::Vector3d(2.0, -1.0, 0.5) * kDeg;
  e.thrust_gain.assign(c.vehicle.vehicle.thrusters.size(), 1.0);
  e.thrust_gain[1] = 0.5;
  e.gyro_bias_rad_s = Eigen::Vector3d(0.0, 0.0, 0.5 * kDeg);
  ASSERT_TRUE(e.any());
  ASSERT_FALSE(validateVehicleErrors(e, c.vehicle.vehicle.thrusters.size()).has_value());
  const VehicleConfig v = withVehicleErrors(c.vehicle, e);
  const CameraParams& n = c.vehicle.camera;
  EXPECT_DOUBLE_EQ(v.camera.intrinsics.fx, 1.03 * n.intrinsics.fx);
  EXPECT_DOUBLE_EQ(v.camera.intrinsics.fy, 1.03 * n.intrinsics.fy);
  EXPECT_DOUBLE_EQ(v.camera.intrinsics.cx, n.intrinsics.cx + 4.0);
  EXPECT_DOUBLE_EQ(v.camera.intrinsics.cy, n.intrinsics.cy - 5.0);
  EXPECT_DOUBLE_EQ(v.camera.distortion[0], -0.1);
  EXPECT_DOUBLE_EQ(v.camera.distortion[1], 0.01);
  EXPECT_NEAR(v.camera.heading_rad, n.heading_rad + 2.0 * kDeg, 1e-12);
  EXPECT_NEAR(v.camera.pitch_rad, n.pitch_rad - 1.0 * kDeg, 1e-12);
  EXPECT_NEAR(v.camera.roll_rad, n.roll_rad + 0.5 * kDeg, 1e-12);
  const auto& t0 = c.vehicle.vehicle.thrusters;
  EXPECT_DOUBLE_EQ(v.vehicle.thrusters[0].max_forward_n, t0[0].max_forward_n);
  EXPECT_DOUBLE_EQ(v.vehicle.thrusters[1].max_forward_n, 0.5 * t0[1].max_forward_n);
  EXPECT_DOUBLE_EQ(v.vehicle.thrusters[1].max_reverse_n, 0.5 * t0[1].max_reverse_n);
  EXPECT_NEAR(v.imu.gyro_bias_rad_s.z(), 0.5 * kDeg, 1e-15);
}

TEST(VehicleErrors, WrongValuesAreRefusedByField) {
  VehicleErrors e;
  e.thrust_gain = {1.0, 1.0};
  auto m = validateVehicleErrors(e, 3);
  ASSERT_TRUE(m.has_value());
  EXPECT_NE(m->find("thrust_gain: 2 entries, the vehicle has 3 thrusters"), std::string::npos)
      << *m;
  e.thrust_gain = {1.0, 0.0, 1.0};
  m = validateVehicleErrors(e, 3);
  ASSERT_TRUE(m.has_value());
  EXPECT_NE(m->find("thrust_gain[1]"), std::string::npos) << *m;
  e = VehicleErrors{};
  e.focal_scale = 3.0;
  m = validateVehicleErrors(e, 3);
  ASSERT_TRUE(m.has_value());
  EXPECT_NE(m->find("focal_scale"), std::string::npos) << *m;
}

// SimWorld runs the vehicle with the errors: its configuration and its camera say so, and
// validateSimConfig checks the errors against the vehicle.
TEST(VehicleErrors, TheWorldRunsTheVehicleWithItsErrors) {
  SimConfig c = testConfig(3.0);
  c.world.vehicle_errors.focal_scale = 0.97;
  c.world.vehicle_errors.thrust_gain.assign(c.vehicle.vehicle.thrusters.size(), 1.2);
  Result<SimWorld> w = SimWorld::create(c, 1);
  ASSERT_TRUE(w.ok()) << w.error().message;
  EXPECT_DOUBLE_EQ(w->config().vehicle.camera.intrinsics.fx, 0.97 * c.vehicle.camera.intrinsics.fx);
  EXPECT_DOUBLE_EQ(w->camera().params().intrinsics.fx, 0.97 * c.vehicle.camera.intrinsics.fx);
  EXPECT_DOUBLE_EQ(w->config().vehicle.vehicle.thrusters[0].max_forward_n,
                   1.2 * c.vehicle.vehicle.thrusters[0].max_forward_n);
  EXPECT_FALSE(w->config().world.vehicle_errors.any());  // applied once
  c.world.vehicle_errors.thrust_gain.push_back(1.0);
  const Result<SimWorld> bad = SimWorld::create(c, 1);
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("world.vehicle_errors.thrust_gain"), std::string::npos)
      << bad.error().message;
}

// A 1.2x surge gain: the same command pushes the vehicle faster than the file's thrusters.
TEST(VehicleErrors, AThrustGainChangesTheThrustDelivered) {
  SimConfig c = testConfig(6.0);
  Result<SimWorld> nominal = SimWorld::create(c, 1);
  c.world.vehicle_errors.thrust_gain.assign(c.vehicle.vehicle.thrusters.size(), 1.2);
  Result<SimWorld> strong = SimWorld::create(c, 1);
  ASSERT_TRUE(nominal.ok() && strong.ok());
  std::array<double, 5> cmd{};
  ASSERT_EQ(c.vehicle.vehicle.thrusters.size(), cmd.size());
  cmd[0] = cmd[1] = 0.5;  // the surge pair (test_vehicles.hpp)
  ASSERT_TRUE(nominal->setThrusterCommands(cmd).ok());
  ASSERT_TRUE(strong->setThrusterCommands(cmd).ok());
  nominal->step(2'000'000'000);
  strong->step(2'000'000'000);
  EXPECT_GT(strong->vehicle().v_body_m_s.x(), 1.05 * nominal->vehicle().v_body_m_s.x());
}

// The fixed gyro bias is added to the drawn one (here zero): what the gyro reads at rest.
TEST(VehicleErrors, AFixedGyroBiasIsWhatTheGyroReadsAtRest) {
  ImuParams p;
  p.gyro_noise_rad_s = 0.0;
  p.gyro_bias_sigma_rad_s = 0.0;
  p.gyro_bias_walk_rad_s_sqrt_s = 0.0;
  p.gyro_bias_rad_s = Eigen::Vector3d(0.1, -0.2, 0.5) * kDeg;
  ImuSensor imu(p, 7);
  const ImuSample s = imu.sample(10'000'000, VehicleState{}, Vector6d::Zero(), 9.81);
  EXPECT_TRUE(s.gyro_rad_s.isApprox(p.gyro_bias_rad_s, 1e-12)) << s.gyro_rad_s.transpose();
  p.gyro_bias_rad_s.x() = std::nan("");
  const std::optional<std::string> e = validateImu(p);
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->find("gyro_bias_rad_s"), std::string::npos);
}

}  // namespace
}  // namespace ssl::sim
