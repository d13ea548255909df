// Tests of the lock-step world: determinism, time stepping, sensor rates, contact, set-up.
#include "sim/sim_world.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "test_vehicles.hpp"

namespace ssl::sim {
namespace {

using testing::testConfig;

struct Recorder : SampleSink {
  std::vector<ImuSample> imu;
  std::vector<DepthSample> depth;
  std::vector<CollisionSample> collision;
  std::vector<FrameEvent> frames;
  void onImu(const ImuSample& s) override { imu.push_back(s); }
  void onDepth(const DepthSample& s) override { depth.push_back(s); }
  void onCollision(const CollisionSample& s) override { collision.push_back(s); }
  void onFrame(const FrameEvent& f) override { frames.push_back(f); }
};

// Bitwise equality of two samples' doubles (determinism means identical, not close).
bool sameBits(const ImuSample& a, const ImuSample& b) {
  return a.t_sample_ns == b.t_sample_ns &&
         std::memcmp(a.q_world_body.coeffs().data(), b.q_world_body.coeffs().data(),
                     4 * sizeof(double)) == 0 &&
         std::memcmp(a.gyro_rad_s.data(), b.gyro_rad_s.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(a.accel_m_s2.data(), b.accel_m_s2.data(), 3 * sizeof(double)) == 0;
}

bool sameBits(const VehicleState& a, const VehicleState& b) {
  return std::memcmp(a.p_world_m.data(), b.p_world_m.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(a.q_world_body.coeffs().data(), b.q_world_body.coeffs().data(),
                     4 * sizeof(double)) == 0 &&
         std::memcmp(a.v_body_m_s.data(), b.v_body_m_s.data(), 3 * sizeof(double)) == 0 &&
         std::memcmp(a.w_body_rad_s.data(), b.w_body_rad_s.data(), 3 * sizeof(double)) == 0;
}

// A busy world: current with gusts, swaying target, thrusters changing every 100 ms.
SimConfig busyConfig() {
  SimConfig c = testConfig(4.0);
  c.world.current.mean_world_m_s = Eigen::Vector3d(0.0, 0.1, 0.0);
  c.world.current.gust_sigma_m_s = 0.05;
  c.world.placement.sway.translation_m = 0.02;
  c.world.placement.sway.rotation_rad = 0.05;
  return c;
}

void drive(SimWorld& w, Recorder* rec, double duration_s, std::int64_t chunk_ns) {
  const auto end_ns = static_cast<std::int64_t>(duration_s * 1e9);
  std::int64_t next_command_ns = 0;
  int k = 0;
  while (w.timeNs() < end_ns) {
    if (w.timeNs() >= next_command_ns) {
      const double a = 0.3 * std::sin(0.7 * k);
      const std::vector<double> u{0.4 + a, 0.4 - a, 0.1, 0.1, a};
      ASSERT_TRUE(w.setThrusterCommands(u).ok());
      next_command_ns += 100'000'000;
      ++k;
    }
    w.step(chunk_ns, rec);
  }
}

TEST(SimWorld, SameSeedGivesBitIdenticalRuns) {
  Result<SimWorld> a = SimWorld::create(busyConfig(), 1234);
  Result<SimWorld> b = SimWorld::create(busyConfig(), 1234);
  Result<SimWorld> other = SimWorld::create(busyConfig(), 1235);
  ASSERT_TRUE(a.ok() && b.ok() && other.ok());
  Recorder ra, rb, ro;
  drive(*a, &ra, 10.0, 2'000'000);
  drive(*b, &rb, 10.0, 2'000'000);
  drive(*other, &ro, 10.0, 2'000'000);
  ASSERT_EQ(ra.imu.size(), rb.imu.size());
  for (std::size_t i = 0; i < ra.imu.size(); ++i) ASSERT_TRUE(sameBits(ra.imu[i], rb.imu[i])) << i;
  for (std::size_t i = 0; i < ra.depth.size(); ++i) {
    ASSERT_EQ(ra.depth[i].pressure_pa, rb.depth[i].pressure_pa);
  }
  EXPECT_TRUE(sameBits(a->vehicle(), b->vehicle()));
  // Another seed: other noise, other gusts, another trajectory.
  EXPECT_FALSE(sameBits(ra.imu[10], ro.imu[10]));
  EXPECT_FALSE(sameBits(a->vehicle(), other->vehicle()));
}

TEST(SimWorld, HowTimeIsChunkedDoesNotMatter) {
  Result<SimWorld> a = SimWorld::create(busyConfig(), 9);
  Result<SimWorld> b = SimWorld::create(busyConfig(), 9);
  ASSERT_TRUE(a.ok() && b.ok());
  Recorder ra, rb;
  drive(*a, &ra, 3.0, 2'000'000);
  drive(*b, &rb, 3.0, 1'000'000);  // half steps: every other call integrates
  EXPECT_TRUE(sameBits(a->vehicle(), b->vehicle()));
  ASSERT_EQ(ra.imu.size(), rb.imu.size());
  EXPECT_TRUE(sameBits(ra.imu.back(), rb.imu.back()));
  // A remainder is carried: 3 ms is one step now and one more with the next 1 ms.
  Result<SimWorld> c = SimWorld::create(busyConfig(), 9);
  c->step(3'000'000);
  EXPECT_EQ(c->timeNs(), 2'000'000);
  c->step(1'000'000);
  EXPECT_EQ(c->timeNs(), 4'000'000);
  c->step(0);
  c->step(-5);
  EXPECT_EQ(c->timeNs(), 4'000'000);
}

TEST(SimWorld, SensorsRunAtTheirRatesWithExactTimestamps) {
  Result<SimWorld> w = SimWorld::create(testConfig(), 3);
  ASSERT_TRUE(w.ok());
  Recorder rec;
  w->step(10'000'000'000, &rec);  // 10 s in one call
  EXPECT_EQ(rec.imu.size(), 1000U);
  EXPECT_EQ(rec.depth.size(), 200U);
  EXPECT_EQ(rec.collision.size(), 500U);
  EXPECT_EQ(rec.frames.size(), 200U);
  for (std::size_t i = 0; i < rec.imu.size(); ++i) {
    ASSERT_EQ(rec.imu[i].t_sample_ns, static_cast<std::int64_t>(i + 1) * 10'000'000);
  }
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    ASSERT_EQ(rec.frames[i].t_sample_ns, static_cast<std::int64_t>(i + 1) * 50'000'000);
    ASSERT_EQ(rec.frames[i].sequence, i);
  }
  EXPECT_EQ(w->counters().frames, 200U);
  EXPECT_EQ(w->counters().steps, 5000U);
}

TEST(SimWorld, OffGridRatesAreSampledAtTheNextStep) {
  SimConfig c = testConfig();
  c.vehicle.camera.fps = 30.0;  // 33.333 ms on a 2 ms grid
  Result<SimWorld> w = SimWorld::create(c, 3);
  ASSERT_TRUE(w.ok());
  Recorder rec;
  w->step(1'000'000'000, &rec);
  ASSERT_EQ(rec.frames.size(), 30U);
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    const auto due = static_cast<std::int64_t>(i + 1) * 33'333'333;
    EXPECT_GE(rec.frames[i].t_sample_ns, due);
    EXPECT_LT(rec.frames[i].t_sample_ns, due + 2'000'000);
  }
}

TEST(SimWorld, DepthAndImuReportTheVehicle) {
  SimConfig c = testConfig();
  c.world.start.position_world_m = Eigen::Vector3d(0.0, 0.0, 3.0);
  Result<SimWorld> w = SimWorld::create(c, 3);
  ASSERT_TRUE(w.ok());
  Recorder rec;
  w->step(2'000'000'000, &rec);
  double depth = 0.0;
  for (const DepthSample& d : rec.depth) depth += d.depth_m / static_cast<double>(rec.depth.size());
  EXPECT_NEAR(depth, 3.0, 0.002);
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  for (const ImuSample& s : rec.imu) accel += s.accel_m_s2 / static_cast<double>(rec.imu.size());
  EXPECT_NEAR((accel - Eigen::Vector3d(0, 0, -9.81)).norm(), 0.0, 0.15);  // bias 0.03 x 3 sigma
}

// Driving into the target: the bumper's ADC passes the controller's 300, the vehicle stops
// at the board instead of passing through it, and the contact is on the target centre.
TEST(SimWorld, DockingIntoTheTargetTripsTheCollisionSensor) {
  Result<SimWorld> w = SimWorld::create(testConfig(3.0), 21);  // nose 2.4 m from the board
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(w->setThrusterCommands(std::vector<double>{0.3, 0.3, 0.0, 0.0, 0.0}).ok());
  Recorder rec;
  double first_contact_s = -1.0;
  double min_distance = 1e9;
  for (int i = 0; i < 3000; ++i) {  // 30 s
    w->step(10'000'000, &rec);
    const Truth t = w->truth();
    min_distance = std::min(min_distance, t.contact.distance_m);
    if (first_contact_s < 0.0 && !rec.collision.empty() && rec.collision.back().adc > 300) {
      first_contact_s = static_cast<double>(w->timeNs()) * 1e-9;
      // At that moment the target centre is within 0.1 m of the nose (scenario C's test).
      EXPECT_LT(t.nose_to_target_m, 0.1);
    }
  }
  ASSERT_GT(first_contact_s, 0.0) << "no contact";
  const Truth end = w->truth();
  EXPECT_TRUE(end.contact.over_board);
  // It hit at ~0.56 m/s (27.5 kg with the surge added mass: 4.3 J): the hull's 3000 N/m
  // would stop it within sqrt(2 * 4.3 / 3000) = 5.4 cm without damping; the damping takes it
  // to less. Then it is held against the board by 9 N of thrust: ~3 mm in.
  EXPECT_GT(min_distance, -0.054);
  EXPECT_LT(min_distance, -0.005);
  EXPECT_NEAR(end.contact.distance_m, -(9.0 - 0.9) / 3000.0, 1e-3);
  EXPECT_NEAR(end.vehicle.v_body_m_s.norm(), 0.0, 1e-3);
  EXPECT_GT(rec.collision.back().adc, 1000);
  // Before the approach the sensor read its baseline.
  EXPECT_LT(rec.collision.front().adc, 40);
}

TEST(SimWorld, RemovedTargetGivesNoContact) {
  SimConfig c = testConfig(3.0);
  TargetEvent remove;
  remove.t_s = 0.0;
  remove.kind = TargetEventKind::kRemove;
  c.world.placement.schedule = {remove};
  Result<SimWorld> w = SimWorld::create(c, 21);
  ASSERT_TRUE(w.ok());
  ASSERT_TRUE(w->setThrusterCommands(std::vector<double>{0.3, 0.3, 0.0, 0.0, 0.0}).ok());
  Recorder rec;
  w->step(20'000'000'000, &rec);
  int above = 0;
  for (const CollisionSample& s : rec.collision) above += s.adc > 300;
  EXPECT_EQ(above, 0);
  // It sailed through where the board was.
  EXPECT_GT(w->vehicle().p_world_m.x(), 3.5);
}

TEST(SimWorld, ThrusterCommandsAreCheckedAndClamped) {
  Result<SimWorld> w = SimWorld::create(testConfig(), 1);
  ASSERT_TRUE(w.ok());
  const Status wrong = w->setThrusterCommands(std::vector<double>{0.1, 0.2});
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.error().message, "setThrusterCommands: expected 5 commands, got 2");
  ASSERT_TRUE(w->setThrusterCommands(std::vector<double>{2.0, -3.0, std::nan(""), 0.5, 0.0}).ok());
  EXPECT_EQ(w->counters().nan_commands, 1U);
  const std::span<const double> u = w->thrusterCommands();
  EXPECT_EQ(u[0], 1.0);
  EXPECT_EQ(u[1], -1.0);
  EXPECT_EQ(u[2], 0.0);
  EXPECT_EQ(u[3], 0.5);
}

TEST(SimWorld, RefusesABadConfigurationNamingTheField) {
  SimConfig c = testConfig();
  c.vehicle.imu.rate_hz = 1000.0;  // faster than the 2 ms step
  Result<SimWorld> w = SimWorld::create(c, 1);
  ASSERT_FALSE(w.ok());
  EXPECT_EQ(w.error().message,
            "vehicle.imu.rate_hz: the period must be >= the integration step (2000000 ns)");
  c = testConfig();
  c.vehicle.camera.supersample = 0;
  EXPECT_EQ(SimWorld::create(c, 1).error().message,
            "vehicle.camera.supersample: must be in [1, 16]");
  c = testConfig();
  c.world.target.patterns[1].radius_m = -0.05;
  EXPECT_EQ(SimWorld::create(c, 1).error().message,
            "world.target.patterns[1].radius_m: must be > 0, got -0.05");
  c = testConfig();
  c.vehicle.vehicle.body.mass_kg = -1.0;
  EXPECT_EQ(SimWorld::create(c, 1).error().message, "vehicle.body.mass_kg: must be > 0, got -1");
}

}  // namespace
}  // namespace ssl::sim
