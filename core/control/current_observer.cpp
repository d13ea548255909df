// CurrentObserver: the nominal model's prediction and the Kalman update on tracker estimates.
#include "control/current_observer.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>

#include "control/field_checks.hpp"

namespace ssl::control {
namespace {

// The model is integrated in steps of at most this (s): its fastest time constant, the sway
// axis' mass over its drag at 1 m/s, is ~0.45 s.
constexpr double kMaxModelStepS = 0.02;
// An estimate whose innovation's squared Mahalanobis distance exceeds this (2 degrees of
// freedom: p = 3e-4) is refused...
constexpr double kGateChi2 = 16.0;
// ...and after this many refused in a row the position is re-seated on the measurement: the
// target moved, or the dead-reckoning drifted beyond its sigma.
constexpr int kReseatAfter = 10;

Eigen::Matrix2d rotation(double yaw_rad) {
  const double c = std::cos(yaw_rad);
  const double s = std::sin(yaw_rad);
  Eigen::Matrix2d r;
  r << c, -s, s, c;
  return r;
}

}  // namespace

Status CurrentObserverConfig::validate(const char* prefix) const {
  const std::string p = std::string(prefix) + ".";
  if (Status s = detail::requirePositive(surge_mass_kg, p + "surge_mass_kg"); !s) return s;
  if (Status s = detail::requirePositive(sway_mass_kg, p + "sway_mass_kg"); !s) return s;
  const struct {
    double v;
    const char* name;
  } non_negative[] = {
      {surge_linear_damping, "surge_linear_damping"},
      {sway_linear_damping, "sway_linear_damping"},
      {surge_quadratic_damping, "surge_quadratic_damping"},
      {sway_quadratic_damping, "sway_quadratic_damping"},
      {current_walk_m_s_sqrt_s, "current_walk_m_s_sqrt_s"},
      {model_walk_m_s_sqrt_s, "model_walk_m_s_sqrt_s"},
      {position_sigma_per_m, "position_sigma_per_m"},
  };
  for (const auto& f : non_negative) {
    if (Status s = detail::requireNonNegative(f.v, p + f.name); !s) return s;
  }
  if (surge_linear_damping + surge_quadratic_damping <= 0.0) {
    return Error{p + "surge_linear_damping: surge_linear_damping + surge_quadratic_damping " +
                 "must be > 0 (the model needs drag)"};
  }
  if (sway_linear_damping + sway_quadratic_damping <= 0.0) {
    return Error{p + "sway_linear_damping: sway_linear_damping + sway_quadratic_damping " +
                 "must be > 0 (the model needs drag)"};
  }
  if (Status s = detail::requirePositive(position_sigma_m, p + "position_sigma_m"); !s) return s;
  if (Status s = detail::requirePositive(initial_sigma_m_s, p + "initial_sigma_m_s"); !s) return s;
  if (Status s = detail::requirePositive(max_current_m_s, p + "max_current_m_s"); !s) return s;
  if (Status s = detail::requirePositive(use_below_sigma_m_s, p + "use_below_sigma_m_s"); !s) {
    return s;
  }
  return {};
}

void CurrentObserver::reset() {
  x_.setZero();
  v_r_.setZero();
  P_.setZero();
  const double c2 = config_.initial_sigma_m_s * config_.initial_sigma_m_s;
  P_(0, 0) = P_(1, 1) = 1.0;  // meaningless until the first sighting seats the position
  P_(2, 2) = P_(3, 3) = c2;
  has_position_ = false;
  rejected_in_row_ = 0;
  rejected_total_ = 0;
}

void CurrentObserver::predict(double dt_s, double yaw_rad, double yaw_rate_rad_s, double surge_n,
                              double sway_n) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s) || !std::isfinite(yaw_rad) ||
      !std::isfinite(yaw_rate_rad_s) || !std::isfinite(surge_n) || !std::isfinite(sway_n)) {
    return;
  }
  const CurrentObserverConfig& c = config_;
  // The water-relative velocity: semi-implicit Euler (the drag implicit, so a long step
  // cannot make it oscillate), in sub-steps.
  const Eigen::Vector2d v0 = v_r_;
  const int n = std::clamp(static_cast<int>(std::ceil(dt_s / kMaxModelStepS)), 1, 100);
  const double h = dt_s / n;
  const double r = yaw_rate_rad_s;
  for (int i = 0; i < n; ++i) {
    const double u = v_r_.x();
    const double v = v_r_.y();
    const double du = c.surge_linear_damping + c.surge_quadratic_damping * std::abs(u);
    const double dv = c.sway_linear_damping + c.sway_quadratic_damping * std::abs(v);
    v_r_.x() = (u + h * (surge_n + c.sway_mass_kg * r * v) / c.surge_mass_kg) /
               (1.0 + h * du / c.surge_mass_kg);
    v_r_.y() = (v + h * (sway_n - c.surge_mass_kg * r * u) / c.sway_mass_kg) /
               (1.0 + h * dv / c.sway_mass_kg);
  }
  // The position: the mean water velocity over the step, turned into the world, plus the
  // current.
  x_.head<2>() += dt_s * (rotation(yaw_rad) * (0.5 * (v0 + v_r_)) + x_.tail<2>());

  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt_s;
  P_ = F * P_ * F.transpose();
  const double qm = c.model_walk_m_s_sqrt_s * c.model_walk_m_s_sqrt_s * dt_s;
  const double qc = c.current_walk_m_s_sqrt_s * c.current_walk_m_s_sqrt_s * dt_s;
  P_(0, 0) += qm;
  P_(1, 1) += qm;
  // The current's variance grows to the initial one at most: the sigma stays bounded when
  // not tracking.
  const double c2 = c.initial_sigma_m_s * c.initial_sigma_m_s;
  P_(2, 2) = std::max(P_(2, 2), std::min(P_(2, 2) + qc, c2));
  P_(3, 3) = std::max(P_(3, 3), std::min(P_(3, 3) + qc, c2));
}

bool CurrentObserver::update(const Eigen::Vector2d& p_level_target_m, double yaw_rad) {
  if (!p_level_target_m.allFinite() || !std::isfinite(yaw_rad)) {
    ++rejected_total_;
    return false;
  }
  const CurrentObserverConfig& c = config_;
  const Eigen::Vector2d z = -(rotation(yaw_rad) * p_level_target_m);
  const double sigma = c.position_sigma_m + c.position_sigma_per_m * p_level_target_m.norm();
  const Eigen::Matrix2d R = sigma * sigma * Eigen::Matrix2d::Identity();
  const auto seat = [&] {
    x_.head<2>() = z;
    P_.block<2, 2>(0, 0) = R;
    P_.block<2, 2>(0, 2).setZero();
    P_.block<2, 2>(2, 0).setZero();
    has_position_ = true;
    rejected_in_row_ = 0;
  };
  if (!has_position_) {
    seat();
    return true;
  }
  const Eigen::Vector2d y = z - x_.head<2>();
  const Eigen::Matrix2d S = P_.block<2, 2>(0, 0) + R;
  const Eigen::LDLT<Eigen::Matrix2d> ldlt(S);
  if (ldlt.info() != Eigen::Success) {
    seat();
    return true;
  }
  if (y.dot(ldlt.solve(y)) > kGateChi2) {
    ++rejected_total_;
    if (++rejected_in_row_ >= kReseatAfter) seat();
    return false;
  }
  rejected_in_row_ = 0;
  // K = P H' S^-1 with H = [I 0]; Joseph form keeps P symmetric and positive.
  const Eigen::Matrix<double, 4, 2> K = ldlt.solve(P_.leftCols<2>().transpose()).transpose();
  Eigen::Matrix4d IKH = Eigen::Matrix4d::Identity();
  IKH.leftCols<2>() -= K;
  const Eigen::Vector4d x = x_ + K * y;
  const Eigen::Matrix4d P = IKH * P_ * IKH.transpose() + K * R * K.transpose();
  if (!x.allFinite() || !P.allFinite()) {
    ++rejected_total_;
    return false;
  }
  x_ = x;
  P_ = 0.5 * (P + P.transpose());
  const double speed = x_.tail<2>().norm();
  if (speed > c.max_current_m_s) x_.tail<2>() *= c.max_current_m_s / speed;
  return true;
}

double CurrentObserver::currentSigma() const { return std::sqrt(std::max(P_(2, 2), P_(3, 3))); }

double CurrentObserver::positionSigma() const { return std::sqrt(std::max(P_(0, 0), P_(1, 1))); }

Eigen::Vector2d CurrentObserver::usableCurrent() const {
  return currentUsable() ? current() : Eigen::Vector2d::Zero();
}

Eigen::Vector2d CurrentObserver::dragForce(const Eigen::Vector2d& v_r_body_m_s) const {
  const CurrentObserverConfig& c = config_;
  const double u = v_r_body_m_s.x();
  const double v = v_r_body_m_s.y();
  return {(c.surge_linear_damping + c.surge_quadratic_damping * std::abs(u)) * u,
          (c.sway_linear_damping + c.sway_quadratic_damping * std::abs(v)) * v};
}

double CurrentObserver::surgeSpeedFor(double surge_n) const {
  const double d = config_.surge_linear_damping;
  const double q = config_.surge_quadratic_damping;
  const double f = std::abs(surge_n);
  const double u = q > 0.0 ? (-d + std::sqrt(d * d + 4.0 * q * f)) / (2.0 * q) : f / d;
  return std::copysign(u, surge_n);
}

}  // namespace ssl::control
