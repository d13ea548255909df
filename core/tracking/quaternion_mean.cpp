// QuaternionMean: the largest eigenvector of the weighted outer-product matrix.
#include "tracking/quaternion_mean.hpp"

#include <Eigen/Eigenvalues>

namespace ssl::tracking {

Eigen::Quaterniond QuaternionMean::mean(double* concentration) const noexcept {
  if (!(total_weight_ > 0.0)) {
    if (concentration != nullptr) *concentration = 0.0;
    return Eigen::Quaterniond::Identity();
  }
  // Symmetric 4x4: the self-adjoint solver's eigenvalues come sorted ascending.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(m_);
  Eigen::Vector4d v = solver.eigenvectors().col(3);
  if (v(3) < 0.0) v = -v;  // coeffs() order is (x, y, z, w)
  if (concentration != nullptr) *concentration = solver.eigenvalues()(3) / total_weight_;
  Eigen::Quaterniond q;
  q.coeffs() = v.normalized();
  return q;
}

}  // namespace ssl::tracking
