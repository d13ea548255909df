// Tests of the vehicle dynamics against closed-form solutions: terminal speeds, thruster lag,
// restoring oscillation, floating depth, energy conservation, following a current.
#include "sim/vehicle_model.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>

#include "test_vehicles.hpp"

namespace ssl::sim {
namespace {

using testing::kSurgeArm;
using testing::kSurgeMaxFwd;
using testing::kSurgeMaxRev;
using testing::terminalSpeed;
using testing::testVehicle;

constexpr double kDt = 0.002;

VehicleModel makeModel(const VehicleParams& p = testVehicle()) {
  Result<VehicleModel> m = VehicleModel::create(p, EnvironmentParams{});
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().message);
  return std::move(m).value();
}

VehicleState deepAtRest() {
  VehicleState s;
  s.p_world_m = Eigen::Vector3d(0.0, 0.0, 20.0);
  return s;
}

// Runs the model for duration_s with constant commands; returns the final state.
VehicleState run(const VehicleModel& m, VehicleState s, double duration_s,
                 const std::array<double, 5>& commands, const Surroundings& env = Surroundings{}) {
  const int n = static_cast<int>(std::lround(duration_s / kDt));
  for (int i = 0; i < n; ++i) m.step(&s, i * kDt, kDt, commands, env);
  return s;
}

double rollOf(const VehicleState& s) {
  const Eigen::Matrix3d R = s.q_world_body.toRotationMatrix();
  return std::atan2(R(2, 1), R(2, 2));
}

double yawOf(const VehicleState& s) {
  const Eigen::Matrix3d R = s.q_world_body.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

TEST(VehicleModel, RefusesBadParametersNamingTheField) {
  VehicleParams p = testVehicle();
  p.body.mass_kg = 0.0;
  Result<VehicleModel> m = VehicleModel::create(p, EnvironmentParams{});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().message, "body.mass_kg: must be > 0, got 0");

  p = testVehicle();
  p.thrusters[2].direction.setZero();
  m = VehicleModel::create(p, EnvironmentParams{});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().message, "thrusters[2].direction: must be a finite, non-zero vector");

  p = testVehicle();
  p.body.quadratic_damping[4] = -1.0;
  m = VehicleModel::create(p, EnvironmentParams{});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().message, "body.quadratic_damping[4]: must be >= 0, got -1");

  p = testVehicle();
  p.thrusters.resize(kMaxThrusters + 1, p.thrusters[0]);
  EXPECT_FALSE(VehicleModel::create(p, EnvironmentParams{}).ok());
}

TEST(VehicleModel, AllocationMatrixIsTheThrusterGeometry) {
  const VehicleModel m = makeModel();
  const auto B = m.allocationMatrix();
  ASSERT_EQ(B.cols(), 5);
  // Port surge thruster at (-0.5, -0.2, 0) pushing +x: force x, moment r x F = (0, 0, 0.2).
  Vector6d port;
  port << 1, 0, 0, 0, 0, kSurgeArm;
  EXPECT_TRUE(B.col(0).isApprox(port)) << B.col(0).transpose();
  // Starboard heave thruster at (0, 0.25, 0) pushing +z (down): roll moment y * Fz = 0.25.
  Vector6d heave;
  heave << 0, 0, 1, 0.25, 0, 0;
  EXPECT_TRUE(B.col(3).isApprox(heave)) << B.col(3).transpose();
}

TEST(VehicleModel, ThrusterCommandMapsToForceWithSaturation) {
  const VehicleModel m = makeModel();
  EXPECT_DOUBLE_EQ(m.thrustForCommand(0, 0.5), 0.5 * kSurgeMaxFwd);
  EXPECT_DOUBLE_EQ(m.thrustForCommand(0, -0.5), -0.5 * kSurgeMaxRev);
  EXPECT_DOUBLE_EQ(m.thrustForCommand(0, 3.0), kSurgeMaxFwd);
  EXPECT_DOUBLE_EQ(m.thrustForCommand(0, -3.0), -kSurgeMaxRev);
  EXPECT_DOUBLE_EQ(m.thrustForCommand(0, std::nan("")), 0.0);
  EXPECT_DOUBLE_EQ(m.thrustForCommand(7, 1.0), 0.0);  // no such thruster
}

TEST(VehicleModel, ThrusterFollowsFirstOrderLag) {
  const VehicleModel m = makeModel();
  VehicleState s = deepAtRest();
  // One time constant (0.1 s = 50 steps): 1 - 1/e of the asked force, exactly.
  s = run(m, s, 0.1, {0.8, 0.0, 0.0, 0.0, 0.0});
  EXPECT_NEAR(s.thrust_n[0], 0.8 * kSurgeMaxFwd * (1.0 - std::exp(-1.0)), 1e-9);
  EXPECT_EQ(s.thrust_n[1], 0.0);
  // Saturated command: settles at the maximum.
  s = run(m, s, 2.0, {5.0, 0.0, 0.0, 0.0, 0.0});
  EXPECT_NEAR(s.thrust_n[0], kSurgeMaxFwd, 1e-6);
}

TEST(VehicleModel, TerminalSurgeSpeedMatchesDamping) {
  const VehicleParams p = testVehicle();
  const VehicleModel m = makeModel(p);
  const double c = 0.6;
  const VehicleState s = run(m, deepAtRest(), 60.0, {c, c, 0.0, 0.0, 0.0});
  const double force = 2.0 * c * kSurgeMaxFwd;
  const double u = terminalSpeed(p.body.linear_damping[0], p.body.quadratic_damping[0], force);
  EXPECT_NEAR(s.v_body_m_s.x(), u, 1e-6 * u);
  EXPECT_NEAR(s.v_body_m_s.y(), 0.0, 1e-9);
  EXPECT_NEAR(s.v_body_m_s.z(), 0.0, 1e-9);
  EXPECT_NEAR(s.w_body_rad_s.norm(), 0.0, 1e-9);
  // It went north, at depth.
  EXPECT_GT(s.p_world_m.x(), 0.9 * u * 55.0);
  EXPECT_NEAR(s.p_world_m.z(), 20.0, 1e-6);
}

TEST(VehicleModel, TerminalHeaveAndSwaySpeedsMatchDamping) {
  const VehicleParams p = testVehicle();
  const VehicleModel m = makeModel(p);
  // Both heave thrusters push down with 0.5: 15 N; the lateral thruster 0.5 alone: 7.5 N.
  const VehicleState s = run(m, deepAtRest(), 40.0, {0.0, 0.0, 0.5, 0.5, 0.5});
  EXPECT_NEAR(s.v_body_m_s.z(),
              terminalSpeed(p.body.linear_damping[2], p.body.quadratic_damping[2], 15.0), 1e-6);
  EXPECT_NEAR(s.v_body_m_s.y(),
              terminalSpeed(p.body.linear_damping[1], p.body.quadratic_damping[1], 7.5), 1e-6);
}

TEST(VehicleModel, YawRateUnderDifferentialThrustMatchesDamping) {
  const VehicleParams p = testVehicle();
  const VehicleModel m = makeModel(p);
  // +F on the port thruster, -F on the starboard one: a pure yaw moment 2 F arm (turning
  // to starboard: positive r), no net surge despite the asymmetric thrusters.
  const double f = 6.0;
  const VehicleState s =
      run(m, deepAtRest(), 40.0, {f / kSurgeMaxFwd, -f / kSurgeMaxRev, 0.0, 0.0, 0.0});
  const double r =
      terminalSpeed(p.body.linear_damping[5], p.body.quadratic_damping[5], 2.0 * f * kSurgeArm);
  EXPECT_NEAR(s.w_body_rad_s.z(), r, 1e-6 * r);
  EXPECT_NEAR(s.v_body_m_s.norm(), 0.0, 1e-9);
  EXPECT_NEAR(s.w_body_rad_s.x(), 0.0, 1e-9);
  EXPECT_NEAR(s.w_body_rad_s.y(), 0.0, 1e-9);
  EXPECT_NEAR(s.q_world_body.norm(), 1.0, 1e-12);
  // Heading advanced at ~r (checked over the last second).
  VehicleState later = s;
  later = run(m, later, 1.0, {f / kSurgeMaxFwd, -f / kSurgeMaxRev, 0.0, 0.0, 0.0});
  double dyaw = yawOf(later) - yawOf(s);
  if (dyaw < 0.0) dyaw += 2.0 * std::numbers::pi;
  EXPECT_NEAR(dyaw, r * 1.0, 1e-6);
}

TEST(VehicleModel, RollFreeDecayMatchesLinearOscillator) {
  VehicleParams p = testVehicle();
  p.body.quadratic_damping.setZero();
  const VehicleModel m = makeModel(p);
  // Linearised roll: (Ix + Kp_dot) phi'' + Kp phi' + B h phi = 0.
  const double inertia = p.body.inertia_kg_m2.x() + p.body.added_mass[3];
  const double stiffness = m.fullBuoyancyN() * 0.03;
  const double damping = p.body.linear_damping[3];
  const double wn = std::sqrt(stiffness / inertia);
  const double zeta = damping / (2.0 * std::sqrt(stiffness * inertia));
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  const double phi0 = 1.0 * std::numbers::pi / 180.0;

  VehicleState s = deepAtRest();
  s.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(phi0, Eigen::Vector3d::UnitX()));
  double worst = 0.0;
  double t = 0.0;
  for (int i = 0; i < 5000; ++i) {  // 10 s, ~7 periods
    m.step(&s, t, kDt, {}, Surroundings{});
    t += kDt;
    const double expected =
        phi0 * std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
    worst = std::max(worst, std::abs(rollOf(s) - expected));
  }
  // sin(phi) vs phi at 1 degree: the nonlinearity is ~5e-5 relative.
  EXPECT_LT(worst, 1e-3 * phi0) << "wn " << wn << " zeta " << zeta;
  // A full decay with the real (quadratic) damping too: back upright.
  const VehicleModel full = makeModel();
  VehicleState r = deepAtRest();
  r.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  r = run(full, r, 60.0, {});
  EXPECT_LT(std::abs(rollOf(r)), 1e-4);
  EXPECT_NEAR(r.p_world_m.y(), 0.0, 0.05);
}

TEST(VehicleModel, PitchRestoresToLevel) {
  const VehicleModel m = makeModel();
  VehicleState s = deepAtRest();
  s.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()));
  s = run(m, s, 60.0, {});
  const Eigen::Vector3d down_body = s.q_world_body.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(down_body.z(), 1.0, 1e-8);
}

TEST(VehicleModel, NeutralVehicleAtRestStaysPut) {
  const VehicleModel m = makeModel();
  const VehicleState s = run(m, deepAtRest(), 60.0, {});
  EXPECT_NEAR((s.p_world_m - Eigen::Vector3d(0, 0, 20)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.nu().norm(), 0.0, 1e-12);
}

TEST(VehicleModel, PositivelyBuoyantVehicleRisesAndFloats) {
  VehicleParams p = testVehicle();
  p.body.displaced_volume_m3 = 0.0255;  // B - W = 0.5 kg * g
  const VehicleModel m = makeModel(p);
  const double net_n = m.fullBuoyancyN() - m.weightN();
  ASSERT_NEAR(net_n, 0.5 * 9.81, 1e-9);
  // Deep: rises at the terminal heave speed (w < 0 is up).
  VehicleState s = run(m, deepAtRest(), 20.0, {});
  const double w = terminalSpeed(p.body.linear_damping[2], p.body.quadratic_damping[2], net_n);
  EXPECT_NEAR(-s.v_body_m_s.z(), w, 1e-6);
  // Then floats at the depth where the submerged fraction holds the weight.
  s = run(m, s, 400.0, {});
  EXPECT_NEAR(s.p_world_m.z(), m.floatingDepthM(), 1e-4);
  EXPECT_NEAR(m.floatingDepthM(), 0.3 * (25.0 / 25.5 - 0.5), 1e-12);
  EXPECT_NEAR(s.v_body_m_s.norm(), 0.0, 1e-4);
}

// Without damping, the Coriolis and added-mass terms do no work and the restoring forces
// derive from a potential: kinetic + potential energy is conserved (up to RK4's error).
TEST(VehicleModel, EnergyIsConservedWithoutDamping) {
  VehicleParams p = testVehicle();
  p.body.linear_damping.setZero();
  p.body.quadratic_damping.setZero();
  const VehicleModel m = makeModel(p);
  VehicleState s = deepAtRest();
  s.q_world_body =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  s.v_body_m_s = Eigen::Vector3d(0.8, -0.3, 0.2);
  s.w_body_rad_s = Eigen::Vector3d(0.4, -0.2, 0.6);
  const double e0 = m.kineticEnergyJ(s) + m.potentialEnergyJ(s);
  const double kinetic0 = m.kineticEnergyJ(s);
  double worst = 0.0;
  for (int i = 0; i < 15000; ++i) {  // 30 s
    m.step(&s, i * kDt, kDt, {}, Surroundings{});
    worst = std::max(worst, std::abs(m.kineticEnergyJ(s) + m.potentialEnergyJ(s) - e0));
  }
  EXPECT_LT(worst, 1e-7 * std::abs(e0) + 1e-9) << "e0 " << e0;
  EXPECT_NEAR(s.q_world_body.norm(), 1.0, 1e-12);
  // The Munk moment and the restoring moment did exchange energy (not a trivial motion).
  EXPECT_GT(std::abs(m.kineticEnergyJ(s) - kinetic0), 1e-3);
}

TEST(VehicleModel, EnergyOnlyDecreasesWithDamping) {
  const VehicleModel m = makeModel();
  VehicleState s = deepAtRest();
  s.v_body_m_s = Eigen::Vector3d(1.0, 0.5, -0.3);
  s.w_body_rad_s = Eigen::Vector3d(0.5, 0.3, -0.8);
  double e = m.kineticEnergyJ(s) + m.potentialEnergyJ(s);
  const double e0 = e;
  for (int i = 0; i < 5000; ++i) {
    m.step(&s, i * kDt, kDt, {}, Surroundings{});
    const double next = m.kineticEnergyJ(s) + m.potentialEnergyJ(s);
    ASSERT_LE(next, e + 1e-9) << "step " << i;
    e = next;
  }
  EXPECT_LT(m.kineticEnergyJ(s), 1e-3 * (e0 - m.potentialEnergyJ(deepAtRest())));
}

class ConstantCurrent : public Surroundings {
 public:
  explicit ConstantCurrent(Eigen::Vector3d v) : v_(std::move(v)) {}
  void current(double, Eigen::Vector3d* v, Eigen::Vector3d* a) const override {
    *v = v_;
    a->setZero();
  }

 private:
  Eigen::Vector3d v_;
};

TEST(VehicleModel, DriftsWithAConstantCurrent) {
  const VehicleModel m = makeModel();
  const ConstantCurrent east(Eigen::Vector3d(0.0, 0.3, 0.0));
  VehicleState s = deepAtRest();
  s.q_world_body = Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()));
  s = run(m, s, 120.0, {}, east);
  const Eigen::Vector3d v_world = s.q_world_body * s.v_body_m_s;
  EXPECT_NEAR((v_world - Eigen::Vector3d(0.0, 0.3, 0.0)).norm(), 0.0, 1e-6);
  // Holding station against it takes the thrust that balances the damping at 0.3 m/s.
  const VehicleParams p = testVehicle();
  VehicleState hold = deepAtRest();
  // Heading east (pi/2), surge thrusters push against the current (westward = backwards).
  hold.q_world_body =
      Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2.0, Eigen::Vector3d::UnitZ()));
  const double drag = p.body.linear_damping[0] * 0.3 + p.body.quadratic_damping[0] * 0.09;
  const double c = -drag / 2.0 / kSurgeMaxRev;
  hold = run(m, hold, 60.0, {c, c, 0.0, 0.0, 0.0}, east);
  EXPECT_NEAR((hold.q_world_body * hold.v_body_m_s).norm(), 0.0, 1e-6);
}

class Gust : public Surroundings {
 public:
  void current(double t, Eigen::Vector3d* v, Eigen::Vector3d* a) const override {
    *v = Eigen::Vector3d(0.2 * std::sin(0.5 * t), 0.1 * std::cos(0.3 * t), 0.0);
    *a = Eigen::Vector3d(0.1 * std::cos(0.5 * t), -0.03 * std::sin(0.3 * t), 0.0);
  }
};

// Added mass and Froude-Krylov together: a neutrally buoyant body with no damping, moving
// with the water, keeps moving with it when the water accelerates.
TEST(VehicleModel, NeutralBodyFollowsAnAcceleratingCurrent) {
  VehicleParams p = testVehicle();
  p.body.linear_damping.setZero();
  p.body.quadratic_damping.setZero();
  const VehicleModel m = makeModel(p);
  const Gust gust;
  VehicleState s = deepAtRest();
  Eigen::Vector3d v0;
  Eigen::Vector3d a0;
  gust.current(0.0, &v0, &a0);
  s.v_body_m_s = v0;
  s = run(m, s, 20.0, {}, gust);
  Eigen::Vector3d v;
  Eigen::Vector3d a;
  gust.current(20.0, &v, &a);
  EXPECT_NEAR((s.v_body_m_s - v).norm(), 0.0, 1e-8);
}

}  // namespace
}  // namespace ssl::sim
