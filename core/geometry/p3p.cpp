// Lambda Twist P3P: degenerate-conic intersection of the two depth quadrics, then refinement.
#include "geometry/p3p.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace ssl::geometry {
namespace {

// The three depth constraints, for pairs (0,1), (0,2), (1,2):
//   lambda_i^2 + lambda_j^2 - 2 b_ij lambda_i lambda_j = a_ij
// with a_ij the squared world distance and b_ij the cosine between the bearings.
constexpr int kPairI[3] = {0, 0, 1};
constexpr int kPairJ[3] = {1, 2, 2};

// Refinement budget: the closed form is already close, a handful of Newton steps on the
// 3x3 system reach machine precision and cost little.
constexpr int kRefineIterations = 5;

// Sine of the smallest angle of the world triangle below which we call the points collinear.
constexpr double kCollinearSin = 1e-9;

// Relative depth difference under which two solutions count as the same one (double roots
// near the danger cylinder produce such pairs).
constexpr double kDuplicateRel = 1e-9;

// tr(adj(A) B) for symmetric A: the rows of adj(A) are cross products of A's columns.
double traceAdjProduct(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return A.col(1).cross(A.col(2)).dot(B.col(0)) + A.col(2).cross(A.col(0)).dot(B.col(1)) +
         A.col(0).cross(A.col(1)).dot(B.col(2));
}

// A well-isolated real root of c3 x^3 + c2 x^2 + c1 x + c0 (c3 != 0, and not small against
// the other coefficients: the caller picks the pencil basis to ensure that). Closed form, then
// Newton polish on the original coefficients because the closed form loses digits when roots
// cluster. Any real root gives a degenerate conic whose line pair carries the real
// intersections; with three real roots we take the one farthest from the other two, since a
// near-double root means two line pairs nearly coincide and the lines are ill-defined.
double cubicRealRoot(double c3, double c2, double c1, double c0) {
  const double a = c2 / c3;
  const double b = c1 / c3;
  const double c = c0 / c3;
  const double a_third = a / 3.0;
  const double p = b - a * a_third;
  const double q = 2.0 * a_third * a_third * a_third - a_third * b + c;
  const double half_q = 0.5 * q;
  const double p_third = p / 3.0;
  const double disc = half_q * half_q + p_third * p_third * p_third;
  double x = 0.0;
  if (disc >= 0.0) {
    // One real root (or a multiple one): Cardano, with the cancellation-free branch first.
    const double sq = std::sqrt(disc);
    const double big = half_q >= 0.0 ? -half_q - sq : -half_q + sq;
    const double u = std::cbrt(big);
    const double v = u != 0.0 ? -p_third / u : 0.0;
    x = u + v - a_third;
  } else {
    // Three real roots, trigonometric form; keep the most isolated one.
    constexpr double kTwoPiThird = 2.0943951023931954923;
    const double m = std::sqrt(-p_third);
    const double phi = std::acos(std::clamp(-half_q / (m * m * m), -1.0, 1.0)) / 3.0;
    const double r[3] = {2.0 * m * std::cos(phi) - a_third,
                         2.0 * m * std::cos(phi - kTwoPiThird) - a_third,
                         2.0 * m * std::cos(phi + kTwoPiThird) - a_third};
    double best_gap = -1.0;
    for (int k = 0; k < 3; ++k) {
      const double gap = std::min(std::abs(r[k] - r[(k + 1) % 3]), std::abs(r[k] - r[(k + 2) % 3]));
      if (gap > best_gap) {
        best_gap = gap;
        x = r[k];
      }
    }
  }
  for (int it = 0; it < 3; ++it) {
    const double f = ((c3 * x + c2) * x + c1) * x + c0;
    const double df = (3.0 * c3 * x + 2.0 * c2) * x + c1;
    if (df == 0.0) break;
    const double step = f / df;
    if (!std::isfinite(step)) break;
    x -= step;
  }
  return x;
}

// Coefficients of det(A + x B) = c[3] x^3 + c[2] x^2 + c[1] x + c[0] for symmetric A, B.
void pencilDeterminant(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B, double (&c)[4]) {
  c[0] = A.determinant();
  c[1] = traceAdjProduct(A, B);
  c[2] = traceAdjProduct(B, A);
  c[3] = B.determinant();
}

// Eigenvector of the symmetric matrix M for eigenvalue sigma: the null direction of
// (M - sigma I), taken as the largest cross product of two of its rows (robust when one row
// is nearly zero or two rows are nearly parallel).
Eigen::Vector3d eigenVector(const Eigen::Matrix3d& M, double sigma) {
  const Eigen::Matrix3d S = M - sigma * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d c01 = S.row(0).transpose().cross(S.row(1).transpose());
  const Eigen::Vector3d c02 = S.row(0).transpose().cross(S.row(2).transpose());
  const Eigen::Vector3d c12 = S.row(1).transpose().cross(S.row(2).transpose());
  const double n01 = c01.squaredNorm();
  const double n02 = c02.squaredNorm();
  const double n12 = c12.squaredNorm();
  if (n01 >= n02 && n01 >= n12) return c01 / std::sqrt(n01);
  if (n02 >= n12) return c02 / std::sqrt(n02);
  return c12 / std::sqrt(n12);
}

double residualNorm(const Eigen::Vector3d& lambda, const double (&a)[3], const double (&b)[3]) {
  double sum = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double li = lambda(kPairI[k]);
    const double lj = lambda(kPairJ[k]);
    const double r = li * li + lj * lj - 2.0 * b[k] * li * lj - a[k];
    sum += r * r;
  }
  return sum;
}

// Gauss-Newton (here Newton, the system is square) on the three depth constraints. A step is
// kept only if it lowers the residual, so a poor Jacobian near the danger cylinder cannot
// make things worse.
void refineDepths(Eigen::Vector3d& lambda, const double (&a)[3], const double (&b)[3]) {
  // Residuals at rounding level of the squared distances cannot be improved; stop there.
  const double tiny = 1e-15 * (a[0] + a[1] + a[2]);
  const double done = tiny * tiny;
  double err = residualNorm(lambda, a, b);
  for (int it = 0; it < kRefineIterations && err > done; ++it) {
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    Eigen::Vector3d r;
    for (int k = 0; k < 3; ++k) {
      const int i = kPairI[k];
      const int j = kPairJ[k];
      const double li = lambda(i);
      const double lj = lambda(j);
      r(k) = li * li + lj * lj - 2.0 * b[k] * li * lj - a[k];
      J(k, i) = 2.0 * (li - b[k] * lj);
      J(k, j) = 2.0 * (lj - b[k] * li);
    }
    // Solve J d = r through the adjugate: fixed size, no pivoting machinery needed.
    const Eigen::Vector3d j0 = J.row(0).transpose();
    const Eigen::Vector3d j1 = J.row(1).transpose();
    const Eigen::Vector3d j2 = J.row(2).transpose();
    const Eigen::Vector3d a0 = j1.cross(j2);
    const double det = j0.dot(a0);
    if (det == 0.0 || !std::isfinite(det)) return;
    Eigen::Matrix3d J_inv;
    J_inv.col(0) = a0;
    J_inv.col(1) = j2.cross(j0);
    J_inv.col(2) = j0.cross(j1);
    const Eigen::Vector3d candidate = lambda - (J_inv * r) / det;
    const double candidate_err = residualNorm(candidate, a, b);
    if (!(candidate_err < err)) return;
    lambda = candidate;
    err = candidate_err;
  }
}

// Right-handed orthonormal frame from a triangle: first axis along p1 - p0, third along the
// normal. Rotations preserve this construction, so R = F_cam * F_world^T exactly.
Eigen::Matrix3d triangleFrame(const Eigen::Vector3d& d01, const Eigen::Vector3d& d02) {
  Eigen::Matrix3d F;
  F.col(0) = d01.normalized();
  F.col(2) = d01.cross(d02).normalized();
  F.col(1) = F.col(2).cross(F.col(0));
  return F;
}

}  // namespace

int solveP3P(const std::array<Eigen::Vector3d, 3>& bearings_cam,
             const std::array<Eigen::Vector3d, 3>& points_world, std::array<P3PSolution, 4>& out) {
  const Eigen::Vector3d& X0 = points_world[0];
  const Eigen::Vector3d d01_world = points_world[1] - X0;
  const Eigen::Vector3d d02_world = points_world[2] - X0;
  const Eigen::Vector3d d12_world = points_world[2] - points_world[1];
  const double a[3] = {d01_world.squaredNorm(), d02_world.squaredNorm(), d12_world.squaredNorm()};
  // Collinear or coincident world points leave a rotation about their line free.
  const double cross_sq = d01_world.cross(d02_world).squaredNorm();
  if (!(cross_sq > kCollinearSin * kCollinearSin * a[0] * a[1])) return 0;

  std::array<Eigen::Vector3d, 3> y;
  for (int i = 0; i < 3; ++i) {
    const double n = bearings_cam[i].norm();
    if (!(n > 0.0) || !std::isfinite(n)) return 0;
    y[i] = bearings_cam[i] / n;
  }
  const double b[3] = {y[0].dot(y[1]), y[0].dot(y[2]), y[1].dot(y[2])};

  // Lambda^T M_ij Lambda = lambda_i^2 + lambda_j^2 - 2 b_ij lambda_i lambda_j; eliminating the
  // scale gives two homogeneous quadrics D1 = a12 M01 - a01 M12, D2 = a12 M02 - a02 M12 that
  // vanish at the true depths.
  Eigen::Matrix3d D1 = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d D2 = Eigen::Matrix3d::Zero();
  {
    const double a01 = a[0];
    const double a02 = a[1];
    const double a12 = a[2];
    D1 << a12, -a12 * b[0], 0.0,             //
        -a12 * b[0], a12 - a01, a01 * b[2],  //
        0.0, a01 * b[2], -a01;
    D2 << a12, 0.0, -a12 * b[1],  //
        0.0, -a02, a02 * b[2],    //
        -a12 * b[1], a02 * b[2], a12 - a02;
  }

  // The degenerate member D0 of the pencil spanned by D1, D2 solves a cubic. The pencil's
  // parameterisation is free; a basis (E1, E2) with det(E2) small would push a root to
  // infinity (it happens: for a symmetric target seen head-on D1 and D2 are themselves
  // degenerate), so scale D1, D2 alike and take E2 as the direction, among four, with the
  // largest determinant. Then D0 = E1 + x E2 with bounded x.
  const double n1 = D1.norm();
  const double n2 = D2.norm();
  if (!(n1 > 0.0) || !(n2 > 0.0)) return 0;
  const Eigen::Matrix3d D1n = D1 / n1;
  const Eigen::Matrix3d D2n = D2 / n2;
  double c[4];
  pencilDeterminant(D1n, D2n, c);
  // det(cos t D1n + sin t D2n) at t = 0, pi/4, pi/2, 3 pi/4 (dropping the common positive
  // factor of the diagonal directions).
  constexpr double kHalfSqrt2 = 0.70710678118654752440;
  const double dir_cos[4] = {1.0, kHalfSqrt2, 0.0, -kHalfSqrt2};
  const double dir_sin[4] = {0.0, kHalfSqrt2, 1.0, kHalfSqrt2};
  int best_dir = 0;
  double best_det = -1.0;
  for (int d = 0; d < 4; ++d) {
    const double co = dir_cos[d];
    const double si = dir_sin[d];
    const double det =
        std::abs(((c[3] * si + c[2] * co) * si + c[1] * co * co) * si + c[0] * co * co * co);
    if (det > best_det) {
      best_det = det;
      best_dir = d;
    }
  }
  if (!(best_det > 0.0)) return 0;
  const Eigen::Matrix3d E2 = dir_cos[best_dir] * D1n + dir_sin[best_dir] * D2n;
  const Eigen::Matrix3d E1 = -dir_sin[best_dir] * D1n + dir_cos[best_dir] * D2n;
  pencilDeterminant(E1, E2, c);
  const double x = cubicRealRoot(c[3], c[2], c[1], c[0]);
  const Eigen::Matrix3d D0 = E1 + x * E2;
  if (!D0.allFinite()) return 0;

  // D0 is singular: its two nonzero eigenvalues are the roots of s^2 - tr s + (sum of
  // principal 2x2 minors), and D0 = s1 e1 e1^T + s2 e2 e2^T.
  const double trace = D0.trace();
  const double minors = D0(0, 0) * D0(1, 1) - D0(0, 1) * D0(0, 1) + D0(0, 0) * D0(2, 2) -
                        D0(0, 2) * D0(0, 2) + D0(1, 1) * D0(2, 2) - D0(1, 2) * D0(1, 2);
  const double half_trace = 0.5 * trace;
  const double eig_disc = std::sqrt(std::max(0.0, half_trace * half_trace - minors));
  // |sigma1| >= |sigma2| so that the ratio below is at most 1.
  const double sigma1 = half_trace >= 0.0 ? half_trace + eig_disc : half_trace - eig_disc;
  if (sigma1 == 0.0) return 0;
  const double sigma2 = minors / sigma1;
  const double ratio = -sigma2 / sigma1;
  // Same-sign eigenvalues: the degenerate conic is a single real point, no real depths.
  // Tiny positive products are rounding of a double line and are clamped.
  if (ratio < -1e-12) return 0;
  const double s = std::sqrt(std::max(0.0, ratio));
  const Eigen::Vector3d e1 = eigenVector(D0, sigma1);
  Eigen::Vector3d e_null = D0.col(0).cross(D0.col(1));
  {
    const Eigen::Vector3d alt1 = D0.col(0).cross(D0.col(2));
    const Eigen::Vector3d alt2 = D0.col(1).cross(D0.col(2));
    if (alt1.squaredNorm() > e_null.squaredNorm()) e_null = alt1;
    if (alt2.squaredNorm() > e_null.squaredNorm()) e_null = alt2;
  }
  // e2 from orthogonality is more accurate than a second eigenvector solve when sigma2 is
  // small; if the null vector is unreliable fall back to the direct solve.
  Eigen::Vector3d e2 = e_null.cross(e1);
  if (e2.squaredNorm() > 0.0) {
    e2.normalize();
  } else {
    e2 = eigenVector(D0, sigma2);
  }

  // On the lines E1 = -x E2 (D0 vanishes there), so either basis quadric gives the same
  // points; take the one that is larger there. Using D1 or D2 directly would fail when one of
  // them is itself the degenerate member (it vanishes identically on its own lines).
  const Eigen::Matrix3d& D = std::abs(x) <= 1.0 ? E2 : E1;

  std::array<Eigen::Vector3d, 4> lambdas;
  int n_lambdas = 0;
  for (int line = 0; line < 2; ++line) {
    const Eigen::Vector3d w =
        line == 0 ? Eigen::Vector3d(e1 - s * e2) : Eigen::Vector3d(e1 + s * e2);
    // Eliminate the depth with the largest line coefficient (best conditioned division).
    int k = 0;
    w.cwiseAbs().maxCoeff(&k);
    const int i = (k + 1) % 3;
    const int j = (k + 2) % 3;
    if (w(k) == 0.0) continue;
    // Lambda = lambda_j * (tau * u + v) on the line w . Lambda = 0.
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    u(i) = 1.0;
    u(k) = -w(i) / w(k);
    v(j) = 1.0;
    v(k) = -w(j) / w(k);
    const Eigen::Vector3d Du = D * u;
    const double qa = u.dot(Du);
    const double qb = v.dot(Du);
    const double qc = v.dot(D * v);
    // qa tau^2 + 2 qb tau + qc = 0, roots in the cancellation-free form.
    const double disc = qb * qb - qa * qc;
    if (disc < 0.0) continue;
    const double sq = std::sqrt(disc);
    const double qq = -(qb + std::copysign(sq, qb));
    double taus[2];
    int n_tau = 0;
    if (qa != 0.0) taus[n_tau++] = qq / qa;
    if (qq != 0.0) taus[n_tau++] = qc / qq;
    for (int r = 0; r < n_tau; ++r) {
      Eigen::Vector3d dir = taus[r] * u + v;
      if (dir.sum() < 0.0) dir = -dir;
      if (!(dir.minCoeff() > 0.0)) continue;
      // Scale from all three constraints at once (a least-squares fit of lambda^2).
      double f_sum = 0.0;
      for (int p = 0; p < 3; ++p) {
        const double di = dir(kPairI[p]);
        const double dj = dir(kPairJ[p]);
        f_sum += di * di + dj * dj - 2.0 * b[p] * di * dj;
      }
      if (!(f_sum > 0.0)) continue;
      Eigen::Vector3d lambda = dir * std::sqrt((a[0] + a[1] + a[2]) / f_sum);
      refineDepths(lambda, a, b);
      if (!lambda.allFinite() || !(lambda.minCoeff() > 0.0)) continue;
      bool duplicate = false;
      for (int m = 0; m < n_lambdas; ++m) {
        if ((lambdas[m] - lambda).cwiseAbs().maxCoeff() <=
            kDuplicateRel * lambda.cwiseAbs().maxCoeff()) {
          duplicate = true;
          break;
        }
      }
      if (!duplicate && n_lambdas < 4) lambdas[n_lambdas++] = lambda;
    }
  }

  // Pose from the camera-frame points lambda_i y_i and the world points via two triangle
  // frames; the centroids fix the translation.
  const Eigen::Matrix3d F_world = triangleFrame(d01_world, d02_world);
  const Eigen::Vector3d centroid_world = (X0 + points_world[1] + points_world[2]) / 3.0;
  int n_out = 0;
  for (int m = 0; m < n_lambdas; ++m) {
    const Eigen::Vector3d Y0 = lambdas[m](0) * y[0];
    const Eigen::Vector3d Y1 = lambdas[m](1) * y[1];
    const Eigen::Vector3d Y2 = lambdas[m](2) * y[2];
    const Eigen::Matrix3d F_cam = triangleFrame(Y1 - Y0, Y2 - Y0);
    P3PSolution sol;
    sol.R_cam_world = F_cam * F_world.transpose();
    sol.t_cam_world = (Y0 + Y1 + Y2) / 3.0 - sol.R_cam_world * centroid_world;
    if (!sol.R_cam_world.allFinite() || !sol.t_cam_world.allFinite()) continue;
    out[static_cast<std::size_t>(n_out++)] = sol;
  }
  return n_out;
}

}  // namespace ssl::geometry
