// CurrentObserver: a known current on a plant that matches its model converges; unseen, the
// estimate is held and its sigma grows; bad input does not poison it.
#include "control/current_observer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace ssl::control {
namespace {

// The observer's own model (Starbug's defaults) integrated finely, in a known current, with a
// fixed target at the origin: the truth the observer is given noisy views of.
struct TruthPlant {
  CurrentObserverConfig m;
  Eigen::Vector2d current = Eigen::Vector2d(0.1, -0.25);  // world NED, m/s
  Eigen::Vector2d p = Eigen::Vector2d(-6.0, 1.0);         // the vehicle, relative to the target
  Eigen::Vector2d v_r = Eigen::Vector2d::Zero();
  double yaw = 0.3;
  double r = 0.0;

  void step(double dt, double surge_n, double sway_n, double yaw_rate) {
    r = yaw_rate;
    constexpr int kN = 50;
    const double h = dt / kN;
    for (int i = 0; i < kN; ++i) {
      const double u = v_r.x();
      const double v = v_r.y();
      const double du = surge_n + m.sway_mass_kg * r * v -
                        (m.surge_linear_damping + m.surge_quadratic_damping * std::abs(u)) * u;
      const double dv = sway_n - m.surge_mass_kg * r * u -
                        (m.sway_linear_damping + m.sway_quadratic_damping * std::abs(v)) * v;
      v_r += h * Eigen::Vector2d(du / m.surge_mass_kg, dv / m.sway_mass_kg);
      const double c = std::cos(yaw);
      const double s = std::sin(yaw);
      p += h * (Eigen::Vector2d(c * v_r.x() - s * v_r.y(), s * v_r.x() + c * v_r.y()) + current);
      yaw += h * r;
    }
  }
  // The target in the level vehicle frame.
  [[nodiscard]] Eigen::Vector2d view() const {
    const double c = std::cos(yaw);
    const double s = std::sin(yaw);
    const Eigen::Vector2d t = -p;
    return {c * t.x() + s * t.y(), -s * t.x() + c * t.y()};
  }
};

// Runs `seconds` of a manoeuvring vehicle (surge varying, slow turns) seen at 10 Hz with the
// configured tracker noise.
void track(CurrentObserver& obs, TruthPlant& plant, double seconds, std::mt19937& rng,
           bool seen = true) {
  constexpr double kDt = 0.05;
  std::normal_distribution<double> n01(0.0, 1.0);
  const CurrentObserverConfig& c = obs.config();
  const int steps = static_cast<int>(std::lround(seconds / kDt));
  for (int i = 0; i < steps; ++i) {
    const double t = i * kDt;
    const double surge = 4.0 + 3.0 * std::sin(0.2 * t);
    const double sway = 2.0 * std::sin(0.13 * t);
    const double yaw_rate = 0.05 * std::sin(0.1 * t);
    plant.step(kDt, surge, sway, yaw_rate);
    obs.predict(kDt, plant.yaw, plant.r, surge, sway);
    if (seen && i % 2 == 0) {
      const Eigen::Vector2d v = plant.view();
      const double sigma = c.position_sigma_m + c.position_sigma_per_m * v.norm();
      obs.update(v + sigma * Eigen::Vector2d(n01(rng), n01(rng)), plant.yaw);
    }
  }
}

TEST(CurrentObserver, DefaultsAreValidAndBadValuesNamed) {
  EXPECT_TRUE(CurrentObserverConfig{}.validate("current").ok());
  CurrentObserverConfig c;
  c.sway_mass_kg = 0.0;
  ASSERT_FALSE(c.validate("current").ok());
  EXPECT_NE(c.validate("current").error().message.find("current.sway_mass_kg"), std::string::npos);
  c = {};
  c.surge_linear_damping = 0.0;
  c.surge_quadratic_damping = 0.0;
  EXPECT_FALSE(c.validate("current").ok());
  c = {};
  c.position_sigma_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.validate("current").ok());
}

// Before any sighting: no position, the current 0 at its initial sigma, nothing fed forward.
TEST(CurrentObserver, StartsUnknown) {
  CurrentObserver obs{CurrentObserverConfig{}};
  EXPECT_FALSE(obs.hasPosition());
  EXPECT_DOUBLE_EQ(obs.currentSigma(), CurrentObserverConfig{}.initial_sigma_m_s);
  obs.predict(0.05, 0.0, 0.0, 10.0, 0.0);
  EXPECT_TRUE(obs.usableCurrent().isZero());
  EXPECT_LE(obs.currentSigma(), CurrentObserverConfig{}.initial_sigma_m_s);
}

// A known current, the vehicle manoeuvring in view of the target: within 0.03 m/s after 60 s
// (the tracker's noise at 2-7 m), the error inside 3 sigma, the sigma under the use threshold.
TEST(CurrentObserver, ConvergesToAKnownCurrent) {
  std::mt19937 rng(7);
  CurrentObserver obs{CurrentObserverConfig{}};
  TruthPlant plant;
  track(obs, plant, 60.0, rng);
  ASSERT_TRUE(obs.hasPosition());
  const double error = (obs.current() - plant.current).norm();
  EXPECT_LT(error, 0.03) << obs.current().transpose();
  EXPECT_LT(error, 3.0 * std::sqrt(2.0) * obs.currentSigma());
  EXPECT_LT(obs.currentSigma(), obs.config().use_below_sigma_m_s);
  EXPECT_TRUE(obs.usableCurrent().isApprox(obs.current()));
  EXPECT_LT((obs.position() - plant.p).norm(), 0.3);
}

// Unseen: the current held exactly, its sigma growing (bounded by the initial sigma), the
// position dead-reckoned: after 10 s of driving blind still within a metre.
TEST(CurrentObserver, HeldAndLessCertainWhenNotTracking) {
  std::mt19937 rng(11);
  CurrentObserver obs{CurrentObserverConfig{}};
  TruthPlant plant;
  track(obs, plant, 60.0, rng);
  const Eigen::Vector2d held = obs.current();
  const double sigma = obs.currentSigma();
  const double p_sigma = obs.positionSigma();
  track(obs, plant, 10.0, rng, /*seen=*/false);
  EXPECT_EQ(obs.current(), held);
  EXPECT_GT(obs.currentSigma(), sigma);
  EXPECT_GT(obs.positionSigma(), p_sigma);
  EXPECT_LT((obs.position() - plant.p).norm(), 1.0);
  track(obs, plant, 100000.0 / 60.0, rng, /*seen=*/false);
  EXPECT_LE(obs.currentSigma(), obs.config().initial_sigma_m_s + 1e-12);
}

// NaN in any input, and a wild estimate, change nothing; a run of consistent estimates far
// from the prediction (the target moved) re-seats the position and keeps the current.
TEST(CurrentObserver, BadInputDoesNotPoisonIt) {
  std::mt19937 rng(3);
  CurrentObserver obs{CurrentObserverConfig{}};
  TruthPlant plant;
  track(obs, plant, 60.0, rng);
  const Eigen::Vector2d c = obs.current();
  const Eigen::Vector2d p = obs.position();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(obs.update(Eigen::Vector2d(nan, 1.0), plant.yaw));
  EXPECT_FALSE(obs.update(plant.view(), nan));
  obs.predict(nan, 0.0, 0.0, 1.0, 1.0);
  obs.predict(0.05, nan, 0.0, 1.0, 1.0);
  obs.predict(0.05, 0.0, 0.0, nan, 1.0);
  obs.predict(0.05, 0.0, std::numeric_limits<double>::infinity(), 1.0, 1.0);
  EXPECT_EQ(obs.current(), c);
  EXPECT_EQ(obs.position(), p);
  EXPECT_FALSE(obs.update(plant.view() + Eigen::Vector2d(40.0, 0.0), plant.yaw));
  EXPECT_EQ(obs.current(), c);
  EXPECT_GE(obs.rejected(), 3);
  // The target moved 5 m: refused at first, then the position follows; the current stays.
  bool accepted = false;
  for (int i = 0; i < 20 && !accepted; ++i) {
    accepted = obs.update(plant.view() + Eigen::Vector2d(5.0, 0.0), plant.yaw);
  }
  EXPECT_TRUE(accepted);
  EXPECT_EQ(obs.current(), c);
  EXPECT_TRUE(obs.current().allFinite());
  EXPECT_TRUE(std::isfinite(obs.currentSigma()));
}

TEST(CurrentObserver, DragForceAndSpeedAreInverse) {
  CurrentObserver obs{CurrentObserverConfig{}};
  for (const double f : {-8.0, -0.5, 0.0, 2.0, 5.0, 20.0}) {
    EXPECT_NEAR(obs.dragForce(Eigen::Vector2d(obs.surgeSpeedFor(f), 0.0)).x(), f, 1e-9) << f;
  }
  // Starbug's sway drag at 0.35 m/s: 25 x 0.35 + 90 x 0.35^2.
  EXPECT_NEAR(obs.dragForce(Eigen::Vector2d(0.0, 0.35)).y(), 19.775, 1e-9);
}

}  // namespace
}  // namespace ssl::control
