// Tests of the simulated IMU, depth sensor and frontal collision sensor.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "sim/collision_sensor.hpp"
#include "sim/depth_sensor.hpp"
#include "sim/imu_sensor.hpp"

namespace ssl::sim {
namespace {

constexpr double kG = 9.81;
constexpr std::int64_t kImuPeriodNs = 10'000'000;

ImuParams noiselessImu() {
  ImuParams p;
  p.attitude_noise_rad = p.heading_noise_rad = p.heading_bias_sigma_rad = 0.0;
  p.gyro_noise_rad_s = p.gyro_bias_sigma_rad_s = p.gyro_bias_walk_rad_s_sqrt_s = 0.0;
  p.accel_noise_m_s2 = p.accel_bias_sigma_m_s2 = 0.0;
  return p;
}

double stddev(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double var = 0.0;
  for (double x : v) var += (x - mean) * (x - mean);
  return std::sqrt(var / static_cast<double>(v.size() - 1));
}

TEST(ImuSensor, NoiselessReadsGravityRatesAndCentripetalAcceleration) {
  ImuSensor imu(noiselessImu(), 1);
  VehicleState s;
  // At rest, level: the accelerometer reads the reaction to gravity, up (-z).
  ImuSample a = imu.sample(0, s, Vector6d::Zero(), kG);
  EXPECT_TRUE(a.accel_m_s2.isApprox(Eigen::Vector3d(0, 0, -kG)));
  EXPECT_TRUE(a.q_world_body.isApprox(s.q_world_body));
  // Rolled 0.3 rad to starboard: gravity has a +y body component, so the reading has -y.
  s.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  a = imu.sample(1, s, Vector6d::Zero(), kG);
  EXPECT_NEAR(a.accel_m_s2.y(), -kG * std::sin(0.3), 1e-12);
  EXPECT_NEAR(a.accel_m_s2.z(), -kG * std::cos(0.3), 1e-12);
  // Steady right turn at u = 1 m/s, r = 0.5 rad/s: centripetal 0.5 m/s^2 to starboard.
  s = VehicleState{};
  s.v_body_m_s = Eigen::Vector3d(1.0, 0.0, 0.0);
  s.w_body_rad_s = Eigen::Vector3d(0.0, 0.0, 0.5);
  a = imu.sample(2, s, Vector6d::Zero(), kG);
  EXPECT_TRUE(a.accel_m_s2.isApprox(Eigen::Vector3d(0, 0.5, -kG)));
  EXPECT_TRUE(a.gyro_rad_s.isApprox(s.w_body_rad_s));
}

TEST(ImuSensor, NoiseAndBiasHaveTheConfiguredStatistics) {
  ImuParams p;
  p.gyro_bias_walk_rad_s_sqrt_s = 0.0;  // constant bias for this test
  ImuSensor imu(p, 7);
  const VehicleState s;
  std::vector<double> gx, ax, heading;
  Eigen::Vector3d gyro_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_mean = Eigen::Vector3d::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const ImuSample a = imu.sample(i * kImuPeriodNs, s, Vector6d::Zero(), kG);
    gx.push_back(a.gyro_rad_s.x());
    ax.push_back(a.accel_m_s2.x());
    const Eigen::Matrix3d R = a.q_world_body.toRotationMatrix();
    heading.push_back(std::atan2(R(1, 0), R(0, 0)));
    gyro_mean += a.gyro_rad_s / n;
    accel_mean += a.accel_m_s2 / n;
  }
  EXPECT_NEAR(stddev(gx), p.gyro_noise_rad_s, 0.03 * p.gyro_noise_rad_s);
  EXPECT_NEAR(stddev(ax), p.accel_noise_m_s2, 0.03 * p.accel_noise_m_s2);
  EXPECT_NEAR(stddev(heading), p.heading_noise_rad, 0.03 * p.heading_noise_rad);
  // Means are the biases (the noise averages out to sigma / sqrt(n)).
  EXPECT_NEAR((gyro_mean - imu.gyroBias()).norm(), 0.0, 5.0 * p.gyro_noise_rad_s / std::sqrt(n));
  EXPECT_NEAR((accel_mean - Eigen::Vector3d(0, 0, -kG) - imu.accelBias()).norm(), 0.0,
              5.0 * p.accel_noise_m_s2 / std::sqrt(n));
  // The biases were drawn (not zero) and differ between seeds.
  EXPECT_GT(imu.gyroBias().norm(), 0.0);
  EXPECT_NE(imu.gyroBias(), ImuSensor(p, 8).gyroBias());
}

TEST(ImuSensor, GyroBiasRandomWalkGrowsWithTheSquareRootOfTime) {
  ImuParams p = noiselessImu();
  p.gyro_bias_walk_rad_s_sqrt_s = 1e-3;
  const VehicleState s;
  std::vector<double> bias_after_25s;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    ImuSensor imu(p, seed);
    for (int i = 0; i <= 2500; ++i) (void)imu.sample(i * kImuPeriodNs, s, Vector6d::Zero(), kG);
    bias_after_25s.push_back(imu.gyroBias().x());
  }
  // sigma = walk * sqrt(25 s) = 0.005 rad/s; 400 draws estimate it within ~11% (3 sigma).
  EXPECT_NEAR(stddev(bias_after_25s), 0.005, 0.00055);
}

TEST(DepthSensor, ReadsThePressureAtTheSensorsDepth) {
  DepthParams p;
  p.position_m = Eigen::Vector3d(0.0, 0.0, -0.1);  // 10 cm above the CG
  const EnvironmentParams env;
  DepthSensor sensor(p, env, 3);
  VehicleState s;
  s.p_world_m = Eigen::Vector3d(1.0, 2.0, 2.0);
  std::vector<double> depth;
  double mean = 0.0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const DepthSample d = sensor.sample(i * 50'000'000LL, s);
    // Quantised to the resolution.
    EXPECT_NEAR(std::remainder(d.pressure_pa, p.resolution_pa), 0.0, 1e-6);
    EXPECT_NEAR(
        d.depth_m,
        (d.pressure_pa - env.surface_pressure_pa) / (env.water_density_kg_m3 * env.gravity_m_s2),
        1e-12);
    depth.push_back(d.depth_m);
    mean += d.depth_m / n;
  }
  const double rho_g = env.water_density_kg_m3 * env.gravity_m_s2;
  EXPECT_NEAR(mean, 1.9, 5.0 * p.noise_pa / rho_g / std::sqrt(n));
  // Noise plus quantisation (resolution^2 / 12).
  const double expected_sigma_m =
      std::sqrt(p.noise_pa * p.noise_pa + p.resolution_pa * p.resolution_pa / 12.0) / rho_g;
  EXPECT_NEAR(stddev(depth), expected_sigma_m, 0.05 * expected_sigma_m);
  // Above the water the sensor reads the surface pressure (to its resolution: it quantises
  // the absolute pressure).
  s.p_world_m.z() = -0.5;
  DepthParams quiet = p;
  quiet.noise_pa = 0.0;
  EXPECT_NEAR(DepthSensor(quiet, env, 3).sample(0, s).depth_m, 0.0, 0.5 * p.resolution_pa / rho_g);
}

// A board facing north (its z axis), 2 m north of the origin at depth 1; the vehicle heads
// north with its nose at `distance_m` in front of the board.
struct BoardFixture {
  Eigen::Isometry3d T_world_target = Eigen::Isometry3d::Identity();
  BoardExtent board{-0.2, 0.2, -0.26, 0.16};
  Eigen::Vector3d nose_m{0.6, 0.0, 0.0};
  CollisionParams params;

  BoardFixture() {
    T_world_target.linear().col(0) = Eigen::Vector3d::UnitY();
    T_world_target.linear().col(1) = Eigen::Vector3d::UnitZ();
    T_world_target.linear().col(2) = Eigen::Vector3d::UnitX();
    T_world_target.translation() = Eigen::Vector3d(2.0, 0.0, 1.0);
  }
  [[nodiscard]] VehicleState vehicleAt(double distance_m, double east_m = 0.0) const {
    VehicleState s;
    s.p_world_m = Eigen::Vector3d(2.0 - distance_m - nose_m.x(), east_m, 1.0);
    return s;
  }
  [[nodiscard]] NoseContact contact(const VehicleState& s) const {
    return noseContact(s, nose_m, T_world_target, board, params);
  }
};

TEST(CollisionSensor, BumperCompressesWithinItsTravelOfTheBoard) {
  const BoardFixture f;
  NoseContact c = f.contact(f.vehicleAt(0.10));
  EXPECT_TRUE(c.over_board);
  EXPECT_NEAR(c.distance_m, 0.10, 1e-12);
  EXPECT_EQ(c.compression_m, 0.0);
  EXPECT_EQ(c.wrench_body, Vector6d::Zero());

  c = f.contact(f.vehicleAt(0.01));
  EXPECT_NEAR(c.compression_m, 0.02, 1e-12);
  // Only the bumper's spring so far (at rest): 30 N/m * 2 cm, pushing the vehicle back.
  EXPECT_NEAR(c.wrench_body[0], -0.6, 1e-9);
  EXPECT_NEAR(c.wrench_body.tail<3>().norm(), 0.0, 1e-12);  // along the axis: no moment

  // Through the face by 1 cm: the hull's stiffness on top of the fully compressed bumper.
  c = f.contact(f.vehicleAt(-0.01));
  EXPECT_NEAR(c.compression_m, 0.03, 1e-12);
  EXPECT_NEAR(c.wrench_body[0], -(0.9 + 30.0), 1e-9);

  // Beside the board, or well behind it: no contact.
  EXPECT_FALSE(f.contact(f.vehicleAt(0.01, 0.5)).over_board);
  EXPECT_FALSE(f.contact(f.vehicleAt(-0.5)).over_board);
  EXPECT_EQ(f.contact(f.vehicleAt(0.01, 0.5)).compression_m, 0.0);
}

TEST(CollisionSensor, OffCentreContactTurnsTheVehicle) {
  const BoardFixture f;
  // Yawed 0.3 rad to starboard, nose 5 mm into the board: the board pushes south, which
  // in body axes is (-F cos 0.3, F sin 0.3, 0), at the nose (0.6, 0, 0).
  VehicleState s = f.vehicleAt(-0.005);
  s.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  s.p_world_m = Eigen::Vector3d(2.005, 0.0, 1.0) - s.q_world_body * f.nose_m;
  const NoseContact c = f.contact(s);
  ASSERT_TRUE(c.over_board);
  const Eigen::Vector3d force_world = s.q_world_body * c.wrench_body.head<3>();
  EXPECT_LT(force_world.x(), 0.0);
  EXPECT_NEAR(force_world.y(), 0.0, 1e-9);
  EXPECT_TRUE(c.wrench_body.tail<3>().isApprox(f.nose_m.cross(c.wrench_body.head<3>())));
  // Pushing back on a nose that points to starboard yaws it further to starboard (r > 0).
  EXPECT_GT(c.wrench_body[5], 0.0);
}

TEST(CollisionSensor, AdcCrossesTheThresholdNearContact) {
  const CollisionParams p;
  CollisionSensor sensor(p, 11);
  const auto mean_adc = [&](double compression_m) {
    double sum = 0.0;
    for (int i = 0; i < 400; ++i) sum += sensor.sample(i, compression_m).adc;
    return sum / 400.0;
  };
  EXPECT_NEAR(mean_adc(0.0), p.baseline_adc, 1.0);
  EXPECT_LT(mean_adc(0.005), 300.0);  // 2.5 cm away
  EXPECT_GT(mean_adc(0.012), 300.0);  // 1.8 cm away
  EXPECT_NEAR(mean_adc(0.015), p.baseline_adc + 0.5 * (1023.0 - p.baseline_adc), 1.0);
  EXPECT_EQ(sensor.sample(0, 0.03).adc <= 1023, true);
  EXPECT_GE(sensor.sample(0, 0.03).adc, 1010);
}

}  // namespace
}  // namespace ssl::sim
