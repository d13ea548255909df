// Circle pose from an ellipse: cone fit, circular sections, scale from the known radius.
#include "geometry/circle_pose.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace ssl::geometry {
namespace {

constexpr int kSamples = 12;

// The circle cut from the cone r^T Q r = 0 (Q in its eigen frame: diag(lambda)) by the plane
// n . p = 1: its centre and radius in that frame. false when the section is not an ellipse.
bool sectionAtUnitDistance(const Eigen::Vector3d& lambda, const Eigen::Vector3d& n,
                           Eigen::Vector3d& centre, double& radius) {
  const Eigen::Vector3d a =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d t1 = n.cross(a).normalized();
  const Eigen::Vector3d t2 = n.cross(t1);
  // Points p = alpha t1 + beta t2 + n; the conic [alpha beta 1] K [alpha beta 1]^T = 0.
  Eigen::Matrix3d P;
  P.col(0) = t1;
  P.col(1) = t2;
  P.col(2) = n;
  const Eigen::Matrix3d K = P.transpose() * lambda.asDiagonal() * P;
  const Eigen::Matrix2d K2 = K.topLeftCorner<2, 2>();
  const double det = K2.determinant();
  if (!(det > 0.0)) return false;
  const Eigen::Vector2d c2 = -K2.inverse() * K.topRightCorner<2, 1>();
  // A circle: K2 = mu I (checked by the caller's tests, not here: the fit is not exact).
  const double mu = 0.5 * K2.trace();
  const double r2 = (c2.dot(K2 * c2) - K(2, 2)) / mu;
  if (!(r2 > 0.0)) return false;
  centre = c2.x() * t1 + c2.y() * t2 + n;
  radius = std::sqrt(r2);
  return true;
}

}  // namespace

Status circlePoses(const CameraModel& camera, const Landmark& l, double radius_m,
                   CirclePoses& out) {
  out = CirclePoses{};
  if (!(l.radius_px > 0.0F) || !(l.minor_px > 0.0F) || !(radius_m > 0.0)) {
    return Error{"circlePoses: the landmark has no measured outline ellipse"};
  }
  const double major = l.radius_px;
  const double minor = l.minor_px;
  const double phi = l.axis_angle_rad;
  const Eigen::Vector2d c_px(l.x, l.y);
  const auto w_opt = camera.unproject(c_px);
  if (!w_opt) return Error{"circlePoses: the landmark's centre is outside the camera model"};
  // The fit's frame: z along the centre's ray, scaled so that the outline spans ~1.
  const Eigen::Vector3d w = w_opt->normalized();
  const Eigen::Vector3d a =
      std::abs(w.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d e1 = w.cross(a).normalized();
  const Eigen::Vector3d e2 = w.cross(e1);
  const double s = major / camera.intrinsics().fx;  // ~ the outline's angular radius
  const Eigen::Vector2d u(std::cos(phi), std::sin(phi));
  const Eigen::Vector2d v(-u.y(), u.x());
  Eigen::Matrix<double, kSamples, 6> A;
  for (int i = 0; i < kSamples; ++i) {
    const double th = 2.0 * std::numbers::pi * i / kSamples;
    const Eigen::Vector2d p = c_px + major * std::cos(th) * u + minor * std::sin(th) * v;
    const auto r = camera.unproject(p);
    if (!r) return Error{"circlePoses: the outline leaves the camera model"};
    const double z = r->dot(w);
    if (!(z > 0.0)) return Error{"circlePoses: the outline spans a hemisphere"};
    const double x = r->dot(e1) / (s * z);
    const double y = r->dot(e2) / (s * z);
    A.row(i) << x * x, x * y, y * y, x, y, 1.0;
  }
  // The conic: the right singular vector of the smallest singular value (via A^T A, which the
  // scaling keeps well conditioned: every column is O(1)).
  const Eigen::Matrix<double, 6, 6> AtA = A.transpose() * A;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> conic(AtA);
  if (conic.info() != Eigen::Success) return Error{"circlePoses: conic fit failed"};
  const Eigen::Matrix<double, 6, 1> q = conic.eigenvectors().col(0);
  // A X^2 + B XY + C Y^2 + D s XZ + E s YZ + F s^2 Z^2 = 0 in (X, Y, Z) = M^T r.
  Eigen::Matrix3d Qf;
  Qf << q(0), 0.5 * q(1), 0.5 * s * q(3), 0.5 * q(1), q(2), 0.5 * s * q(4), 0.5 * s * q(3),
      0.5 * s * q(4), s * s * q(5);
  Eigen::Matrix3d M;
  M.col(0) = e1;
  M.col(1) = e2;
  M.col(2) = w;
  Eigen::Matrix3d Q = M * Qf * M.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> cone(Q);
  if (cone.info() != Eigen::Success) return Error{"circlePoses: cone decomposition failed"};
  Eigen::Vector3d lam = cone.eigenvalues();  // ascending
  Eigen::Matrix3d V = cone.eigenvectors();
  // Two positive, one negative: flip the sign of Q if it is the other way round.
  if (lam(1) < 0.0) {
    lam = -lam.reverse().eval();
    V = V.rowwise().reverse().eval();
  }
  // Now ascending again: lam(0) < 0 < lam(1) <= lam(2). Reorder to (l1, l2, l3) =
  // (lam(2), lam(1), lam(0)) with eigenvectors to match.
  const double l1 = lam(2);
  const double l2 = lam(1);
  const double l3 = lam(0);
  if (!(l2 > 0.0) || !(l3 < 0.0)) return Error{"circlePoses: the outline is not an ellipse"};
  Eigen::Matrix3d E;
  E.col(0) = V.col(2);
  E.col(1) = V.col(1);
  E.col(2) = V.col(0);
  const Eigen::Vector3d lambda(l1, l2, l3);
  const double ka = std::sqrt(std::max(0.0, l1 - l2));
  const double kb = std::sqrt(l2 - l3);
  for (int sign = 0; sign < 2; ++sign) {
    const Eigen::Vector3d n_e = Eigen::Vector3d(ka, 0.0, sign == 0 ? kb : -kb).normalized();
    Eigen::Vector3d centre_e;
    double radius_e = 0.0;
    if (!sectionAtUnitDistance(lambda, n_e, centre_e, radius_e)) continue;
    Eigen::Vector3d centre = E * centre_e * (radius_m / radius_e);
    Eigen::Vector3d normal = E * n_e;
    // The other nappe (behind the camera) is the same section mirrored through the apex.
    if (centre.dot(w) < 0.0) centre = -centre;
    if (normal.dot(centre) < 0.0) normal = -normal;
    if (!centre.allFinite() || !normal.allFinite()) continue;
    if (out.count == 1 && std::acos(std::clamp(normal.dot(out.solutions[0].normal_cam), -1.0,
                                               1.0)) < kSameNormalRad) {
      continue;
    }
    out.solutions[static_cast<std::size_t>(out.count++)] = {centre, normal};
  }
  if (out.count == 0) return Error{"circlePoses: no circular section"};
  return Status::okStatus();
}

}  // namespace ssl::geometry
