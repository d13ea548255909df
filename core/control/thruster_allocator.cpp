// ThrusterAllocator: weighted pseudo-inverse at configuration, priority scaling per step.
#include "control/thruster_allocator.hpp"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "control/field_checks.hpp"

namespace ssl::control {
namespace {

// Largest s in [0, 1] with |base_i + s * add_i| <= 1 for every thruster i (base within bounds).
double headroom(const ThrusterCommands& base, const ThrusterCommands& add, int n) {
  double s = 1.0;
  for (int i = 0; i < n; ++i) {
    const double a = add[i];
    if (a > 0.0) {
      s = std::min(s, (1.0 - base[i]) / a);
    } else if (a < 0.0) {
      s = std::min(s, (-1.0 - base[i]) / a);
    }
  }
  return std::clamp(s, 0.0, 1.0);
}

}  // namespace

Result<ThrusterAllocator> ThrusterAllocator::create(const AllocationConfig& config) {
  const int n = config.thruster_count;
  if (n < 1 || n > kMaxThrusters) {
    return Error{"allocation.thruster_count: must be in 1.." + std::to_string(kMaxThrusters) +
                 ", got " + std::to_string(n)};
  }
  for (int c = 0; c < n; ++c) {
    for (int r = 0; r < kAxes; ++r) {
      if (!std::isfinite(config.matrix(r, c))) {
        return Error{"allocation.matrix[" + std::to_string(r) + "][" + std::to_string(c) +
                     "]: must be finite, got " + detail::formatNumber(config.matrix(r, c))};
      }
    }
    if (config.matrix.col(c).isZero(0.0)) {
      return Error{"allocation.matrix: column " + std::to_string(c) + " (thruster " +
                   std::to_string(c) + ") is all zero"};
    }
    const double w = config.weights[c];
    if (!std::isfinite(w) || w <= 0.0) {
      return Error{"allocation.weights[" + std::to_string(c) + "]: must be finite and > 0, got " +
                   detail::formatNumber(w)};
    }
  }
  for (int a = 0; a < kAxes; ++a) {
    const int p = config.axis_priority[a];
    if (p < 0 || p >= kAxes) {
      return Error{"allocation.axis_priority." + std::string(axisName(a)) + ": must be in 0.." +
                   std::to_string(kAxes - 1) + ", got " + std::to_string(p)};
    }
  }

  ThrusterAllocator t;
  t.config_ = config;
  // u = W^-1/2 (B W^-1/2)^+ w minimises sum w_i u_i^2 among the least-squares solutions.
  Eigen::MatrixXd b = config.matrix.leftCols(n);
  Eigen::VectorXd w_inv_sqrt(n);
  for (int c = 0; c < n; ++c) w_inv_sqrt[c] = 1.0 / std::sqrt(config.weights[c]);
  const Eigen::MatrixXd bw = b * w_inv_sqrt.asDiagonal();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(bw, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  const double tol = 1e-9 * std::max(1.0, sv.size() > 0 ? sv[0] : 0.0);
  Eigen::VectorXd sv_inv = Eigen::VectorXd::Zero(sv.size());
  for (Eigen::Index i = 0; i < sv.size(); ++i) {
    if (sv[i] > tol) {
      sv_inv[i] = 1.0 / sv[i];
      ++t.rank_;
    }
  }
  const Eigen::MatrixXd pinv =
      w_inv_sqrt.asDiagonal() * svd.matrixV() * sv_inv.asDiagonal() * svd.matrixU().transpose();
  t.pinv_.topRows(n) = pinv;
  // Axis a is controllable when B B+ maps its unit wrench onto itself.
  const Eigen::MatrixXd projection = b * pinv;
  for (int a = 0; a < kAxes; ++a) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(kAxes);
    e[a] = 1.0;
    t.controllable_[a] = (projection * e - e).norm() < 1e-6;
  }
  std::array<int, kAxes> sorted = config.axis_priority;
  std::sort(sorted.begin(), sorted.end());
  for (int i = 0; i < kAxes; ++i) {
    if (t.level_count_ == 0 || sorted[i] != t.levels_[t.level_count_ - 1]) {
      t.levels_[t.level_count_++] = sorted[i];
    }
  }
  return t;
}

Allocation ThrusterAllocator::allocate(const Wrench& demand) const {
  Allocation out;
  const int n = config_.thruster_count;
  if (!demand.allFinite()) {
    out.saturated = true;  // refuse a bad demand: all thrusters off
    out.level_scale.fill(0.0);
    return out;
  }
  const ThrusterCommands full = pinv_ * demand;
  if (full.head(n).cwiseAbs().maxCoeff() <= 1.0) {
    out.commands = full;
  } else {
    out.saturated = true;
    ThrusterCommands acc = ThrusterCommands::Zero();
    for (int l = 0; l < level_count_; ++l) {
      Wrench part = Wrench::Zero();
      for (int a = 0; a < kAxes; ++a) {
        if (config_.axis_priority[a] == levels_[l]) part[a] = demand[a];
      }
      const ThrusterCommands u = pinv_ * part;
      const double s = headroom(acc, u, n);
      acc += s * u;
      out.level_scale[levels_[l]] = s;
    }
    // Rounding may leave a command a hair outside the bounds.
    out.commands = acc.cwiseMax(-1.0).cwiseMin(1.0);
  }
  out.achieved = config_.matrix * out.commands;
  return out;
}

}  // namespace ssl::control
