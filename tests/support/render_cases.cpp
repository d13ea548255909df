// The exact outline of a projected circle, for the render-based tests (render_cases.hpp).
#include "render_cases.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace ssl::testing {

void outlineEllipse(const render::PinholeIntrinsics& cam, const Eigen::Isometry3d& T,
                    const Eigen::Vector2d& centre_target, double radius_m, Truth& out) {
  constexpr int kN = 72;
  Eigen::Matrix<double, kN, 2> pts;
  for (int i = 0; i < kN; ++i) {
    const double a = 2.0 * 3.14159265358979323846 * i / kN;
    const Eigen::Vector3d c = T * Eigen::Vector3d(centre_target.x() + radius_m * std::cos(a),
                                                  centre_target.y() + radius_m * std::sin(a), 0.0);
    pts(i, 0) = cam.fx * c.x() / c.z() + cam.cx;
    pts(i, 1) = cam.fy * c.y() / c.z() + cam.cy;
  }
  // Centred and scaled to ~1 for conditioning.
  const Eigen::RowVector2d mean = pts.colwise().mean();
  const double scale = (pts.rowwise() - mean).cwiseAbs().maxCoeff();
  Eigen::Matrix<double, kN, 6> D;
  for (int i = 0; i < kN; ++i) {
    const double x = (pts(i, 0) - mean(0)) / scale;
    const double y = (pts(i, 1) - mean(1)) / scale;
    D.row(i) << x * x, x * y, y * y, x, y, 1.0;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(D, Eigen::ComputeFullV);
  const Eigen::VectorXd k = svd.matrixV().col(5);
  Eigen::Matrix2d Q;
  Q << k(0), 0.5 * k(1), 0.5 * k(1), k(2);
  const Eigen::Vector2d c0 = Q.ldlt().solve(Eigen::Vector2d(-0.5 * k(3), -0.5 * k(4)));
  const double f0 = c0.dot(Q * c0) + k(3) * c0.x() + k(4) * c0.y() + k(5);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(Q);
  // Eigenvalues ascending: the smaller (in magnitude, same sign as -f0) is the major axis.
  const double l0 = eig.eigenvalues()(0);
  const double l1 = eig.eigenvalues()(1);
  const double a0 = std::sqrt(-f0 / l0) * scale;
  const double a1 = std::sqrt(-f0 / l1) * scale;
  const bool first_major = a0 >= a1;
  out.major_px = first_major ? a0 : a1;
  out.minor_px = first_major ? a1 : a0;
  const Eigen::Vector2d dir = eig.eigenvectors().col(first_major ? 0 : 1);
  double angle = std::atan2(dir.y(), dir.x());
  if (angle < 0.0) angle += 3.14159265358979323846;
  if (angle >= 3.14159265358979323846) angle -= 3.14159265358979323846;
  out.axis_angle_rad = angle;
  out.ellipse_u = mean(0) + scale * c0.x();
  out.ellipse_v = mean(1) + scale * c0.y();
}

}  // namespace ssl::testing
