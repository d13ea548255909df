// QuaternionMean: weighted average of rotations by Markley's eigenvector method.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ssl::tracking {

// The average rotation minimising the weighted sum of squared chordal distances
// (Markley, Cheng, Crassidis, Oshman, "Averaging Quaternions", JGCD 2007): the unit
// eigenvector of M = sum_k w_k q_k q_k^T for its largest eigenvalue. Unlike averaging the
// components, it does not depend on the sign of each q_k (q and -q are the same rotation,
// and q q^T is the same for both) and gives a proper unit quaternion. Fixed-size Eigen types
// only: nothing is allocated.
class QuaternionMean {
 public:
  void reset() noexcept {
    m_.setZero();
    total_weight_ = 0.0;
  }

  // Adds q (need not be normalised: it is, here) with weight w >= 0.
  void add(const Eigen::Quaterniond& q, double w) noexcept {
    const Eigen::Vector4d v = q.coeffs().normalized();
    m_.noalias() += w * v * v.transpose();
    total_weight_ += w;
  }

  [[nodiscard]] double totalWeight() const noexcept { return total_weight_; }

  // The mean, with w >= 0 (the sign convention of the output); identity when nothing has
  // weight. `concentration`, if given, receives the largest eigenvalue over the total weight:
  // 1 when all rotations agree, 1/4 for rotations spread uniformly (it is E[cos^2(a/2)] with
  // a the angle from the mean).
  [[nodiscard]] Eigen::Quaterniond mean(double* concentration = nullptr) const noexcept;

 private:
  Eigen::Matrix4d m_ = Eigen::Matrix4d::Zero();
  double total_weight_ = 0.0;
};

}  // namespace ssl::tracking
