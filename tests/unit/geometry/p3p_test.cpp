// Tests for the Lambda Twist P3P solver: random accuracy sweep, known cases, degenerate input.
#include "geometry/p3p.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>

// The counting global operator new / delete (only this file of the test executable has it).
#include "alloc_counter.hpp"

namespace ssl::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRotTolRad = 1e-6;
constexpr double kRelTransTol = 1e-6;
constexpr double kReprojTolRad = 1e-6;

struct Config {
  std::array<Eigen::Vector3d, 3> points_world;
  std::array<Eigen::Vector3d, 3> bearings_cam;
  Eigen::Matrix3d R_cam_world;
  Eigen::Vector3d t_cam_world;
};

// Rotation angle between two rotations, accurate for tiny angles (unlike acos of the trace):
// ||R_a - R_b||_F = 2 sqrt(2) sin(theta / 2).
double rotationErrorRad(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const double chord = (R_a - R_b).norm() / (2.0 * std::sqrt(2.0));
  return 2.0 * std::asin(std::min(1.0, chord));
}

double angleBetween(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

// Uniform random rotation (Shoemake's method for a uniform unit quaternion).
Eigen::Matrix3d randomRotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double u1 = uni(rng);
  const double u2 = uni(rng);
  const double u3 = uni(rng);
  const double s1 = std::sqrt(1.0 - u1);
  const double s2 = std::sqrt(u1);
  const Eigen::Quaterniond q(s2 * std::cos(2.0 * kPi * u3), s1 * std::sin(2.0 * kPi * u2),
                             s1 * std::cos(2.0 * kPi * u2), s2 * std::sin(2.0 * kPi * u3));
  return q.normalized().toRotationMatrix();
}

void computeBearings(Config& c) {
  for (int i = 0; i < 3; ++i) {
    c.bearings_cam[i] = (c.R_cam_world * c.points_world[i] + c.t_cam_world).normalized();
  }
}

// Well-conditioned random configuration: points in [-1,1]^3, pairwise >= 0.1 apart, triangle
// area > 0.01, every point 2..10 m in front of the camera (camera-frame z).
Config randomConfig(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> box(-1.0, 1.0);
  std::uniform_real_distribution<double> depth(3.0, 9.0);
  std::uniform_real_distribution<double> lateral(-0.5, 0.5);
  Config c;
  for (;;) {
    for (auto& p : c.points_world) p = Eigen::Vector3d(box(rng), box(rng), box(rng));
    const auto& X = c.points_world;
    const double min_sep =
        std::min({(X[0] - X[1]).norm(), (X[0] - X[2]).norm(), (X[1] - X[2]).norm()});
    const double area = 0.5 * (X[1] - X[0]).cross(X[2] - X[0]).norm();
    if (min_sep >= 0.1 && area > 0.01) break;
  }
  const Eigen::Vector3d centroid_world =
      (c.points_world[0] + c.points_world[1] + c.points_world[2]) / 3.0;
  for (;;) {
    c.R_cam_world = randomRotation(rng);
    const double d = depth(rng);
    const Eigen::Vector3d centroid_cam(lateral(rng) * d, lateral(rng) * d, d);
    c.t_cam_world = centroid_cam - c.R_cam_world * centroid_world;
    bool ok = true;
    for (const auto& p : c.points_world) {
      const double z = (c.R_cam_world * p + c.t_cam_world).z();
      ok = ok && z >= 2.0 && z <= 10.0;
    }
    if (ok) break;
  }
  computeBearings(c);
  return c;
}

struct Match {
  bool found = false;
  double rot_err_rad = 0.0;
  double rel_trans_err = 0.0;
};

// Best solution against the true pose (smallest rotation error plus translation error).
Match bestMatch(const Config& c, const std::array<P3PSolution, 4>& sols, int n) {
  Match best;
  double best_score = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const double rot = rotationErrorRad(sols[k].R_cam_world, c.R_cam_world);
    const double trans = (sols[k].t_cam_world - c.t_cam_world).norm() / c.t_cam_world.norm();
    if (rot + trans < best_score) {
      best_score = rot + trans;
      best.rot_err_rad = rot;
      best.rel_trans_err = trans;
    }
  }
  best.found = n > 0 && best.rot_err_rad < kRotTolRad && best.rel_trans_err < kRelTransTol;
  return best;
}

double minBearingAngleRad(const Config& c) {
  const auto& y = c.bearings_cam;
  return std::min({angleBetween(y[0], y[1]), angleBetween(y[0], y[2]), angleBetween(y[1], y[2])});
}

// Relative distance of the camera centre to the danger cylinder (circumscribed cylinder of the
// triangle, axis along the plane normal): 0 on the cylinder.
double dangerCylinderDistance(const Config& c) {
  const auto& X = c.points_world;
  const Eigen::Vector3d a = X[1] - X[0];
  const Eigen::Vector3d b = X[2] - X[0];
  const Eigen::Vector3d n = a.cross(b);
  const Eigen::Vector3d circ_offset =
      (a.squaredNorm() * b - b.squaredNorm() * a).cross(n) / (2.0 * n.squaredNorm());
  const Eigen::Vector3d circumcentre = X[0] + circ_offset;
  const double radius = circ_offset.norm();
  const Eigen::Vector3d centre_world = -c.R_cam_world.transpose() * c.t_cam_world;
  Eigen::Vector3d d = centre_world - circumcentre;
  const Eigen::Vector3d n_unit = n.normalized();
  d -= d.dot(n_unit) * n_unit;
  return std::abs(d.norm() - radius) / radius;
}

// Condition number of the depth-equation Jacobian at the true depths; it is singular exactly
// on the danger cylinder, so this is the problem's own sensitivity.
double depthJacobianCondition(const Config& c) {
  Eigen::Vector3d lambda;
  for (int i = 0; i < 3; ++i)
    lambda(i) = (c.R_cam_world * c.points_world[i] + c.t_cam_world).norm();
  const int pi[3] = {0, 0, 1};
  const int pj[3] = {1, 2, 2};
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const double bk = c.bearings_cam[pi[k]].dot(c.bearings_cam[pj[k]]);
    J(k, pi[k]) = 2.0 * (lambda(pi[k]) - bk * lambda(pj[k]));
    J(k, pj[k]) = 2.0 * (lambda(pj[k]) - bk * lambda(pi[k]));
  }
  // Singular values from the eigenvalues of J^T J (ascending).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(J.transpose() * J, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = eig.eigenvalues();
  return std::sqrt(ev(2) / std::max(ev(0), std::numeric_limits<double>::min()));
}

// Every solution maps each world point onto its bearing with positive depth.
void expectSolutionsConsistent(const Config& c, const std::array<P3PSolution, 4>& sols, int n,
                               double* max_reproj_rad = nullptr) {
  for (int k = 0; k < n; ++k) {
    ASSERT_TRUE(sols[k].R_cam_world.allFinite());
    ASSERT_TRUE(sols[k].t_cam_world.allFinite());
    EXPECT_NEAR(
        (sols[k].R_cam_world.transpose() * sols[k].R_cam_world - Eigen::Matrix3d::Identity())
            .norm(),
        0.0, 1e-9);
    EXPECT_GT(sols[k].R_cam_world.determinant(), 0.0);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d p_cam = sols[k].R_cam_world * c.points_world[i] + sols[k].t_cam_world;
      EXPECT_GT(p_cam.dot(c.bearings_cam[i]), 0.0);
      const double err = angleBetween(p_cam, c.bearings_cam[i]);
      EXPECT_LT(err, kReprojTolRad) << "solution " << k << " point " << i;
      if (max_reproj_rad != nullptr) *max_reproj_rad = std::max(*max_reproj_rad, err);
    }
  }
}

TEST(P3P, RandomConfigurationsRecoverTruePose) {
  constexpr int kConfigs = 100000;
  constexpr double kNearDegenerateAngleRad = 1.0 * kPi / 180.0;
  // Poor conditioning: within 5% (of the circumradius) of the danger cylinder, or a depth
  // Jacobian condition number above 1e4 (errors are amplified by that much).
  constexpr double kNearCylinderRel = 0.05;
  constexpr double kPoorCondition = 1e4;
  std::mt19937_64 rng(20240611);
  int successes = 0;
  int fail_near_degenerate = 0;
  int fail_well_conditioned = 0;
  int total_solutions = 0;
  double max_rot_err = 0.0;
  double max_trans_err = 0.0;
  double max_rot_err_ok = 0.0;
  double max_trans_err_ok = 0.0;
  double worst_cond_failure = 0.0;
  std::array<P3PSolution, 4> sols;
  for (int n = 0; n < kConfigs; ++n) {
    const Config c = randomConfig(rng);
    const int count = solveP3P(c.bearings_cam, c.points_world, sols);
    ASSERT_GE(count, 0);
    ASSERT_LE(count, 4);
    total_solutions += count;
    const Match m = bestMatch(c, sols, count);
    if (count > 0) {
      max_rot_err = std::max(max_rot_err, m.rot_err_rad);
      max_trans_err = std::max(max_trans_err, m.rel_trans_err);
    }
    if (m.found) {
      ++successes;
      max_rot_err_ok = std::max(max_rot_err_ok, m.rot_err_rad);
      max_trans_err_ok = std::max(max_trans_err_ok, m.rel_trans_err);
      continue;
    }
    const double min_angle = minBearingAngleRad(c);
    const double cyl = dangerCylinderDistance(c);
    const double cond = depthJacobianCondition(c);
    worst_cond_failure = std::max(worst_cond_failure, cond);
    const bool near_degenerate =
        min_angle < kNearDegenerateAngleRad || cyl < kNearCylinderRel || cond > kPoorCondition;
    if (near_degenerate) {
      ++fail_near_degenerate;
    } else {
      ++fail_well_conditioned;
    }
    std::printf(
        "  failure #%d (%s): %d solutions, rot err %.3g rad, rel trans err %.3g, min bearing "
        "angle %.3g deg, danger-cylinder distance %.3g, depth Jacobian cond %.3g\n",
        n, near_degenerate ? "near-degenerate" : "well-conditioned", count, m.rot_err_rad,
        m.rel_trans_err, min_angle * 180.0 / kPi, cyl, cond);
  }
  std::printf(
      "P3P sweep: %d / %d configurations recover the true pose (%.4f%%); failures: %d "
      "near-degenerate, %d well-conditioned; mean solutions per config %.3f\n",
      successes, kConfigs, 100.0 * successes / kConfigs, fail_near_degenerate,
      fail_well_conditioned, static_cast<double>(total_solutions) / kConfigs);
  std::printf(
      "P3P sweep: max error of the best solution over all configs: rot %.3g rad, rel trans "
      "%.3g; over successes: rot %.3g rad, rel trans %.3g\n",
      max_rot_err, max_trans_err, max_rot_err_ok, max_trans_err_ok);
  EXPECT_GE(successes, kConfigs - kConfigs / 1000);  // at least 99.9 %
}

TEST(P3P, EquilateralTargetHeadOn) {
  constexpr double kSide_m = 0.18;
  constexpr double kDistance_m = 1.5;
  const double circumradius_m = kSide_m / std::sqrt(3.0);
  Config c;
  for (int i = 0; i < 3; ++i) {
    const double angle = 2.0 * kPi * i / 3.0 + kPi / 2.0;
    c.points_world[i] =
        Eigen::Vector3d(circumradius_m * std::cos(angle), circumradius_m * std::sin(angle), 0.0);
  }
  // Camera on the triangle's axis, looking at it: X_cam = X_world + (0, 0, 1.5).
  c.R_cam_world = Eigen::Matrix3d::Identity();
  c.t_cam_world = Eigen::Vector3d(0.0, 0.0, kDistance_m);
  computeBearings(c);
  std::array<P3PSolution, 4> sols;
  const int count = solveP3P(c.bearings_cam, c.points_world, sols);
  std::printf("Equilateral 0.18 m head-on at 1.5 m: %d real solutions\n", count);
  EXPECT_TRUE(count == 2 || count == 4) << count;
  const Match m = bestMatch(c, sols, count);
  std::printf("  true pose: rot err %.3g rad, rel trans err %.3g\n", m.rot_err_rad,
              m.rel_trans_err);
  EXPECT_TRUE(m.found);
  double max_reproj = 0.0;
  expectSolutionsConsistent(c, sols, count, &max_reproj);
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d centre = -sols[k].R_cam_world.transpose() * sols[k].t_cam_world;
    std::printf("  solution %d: camera centre (%.6f, %.6f, %.6f) m, tilt %.4f deg\n", k, centre.x(),
                centre.y(), centre.z(),
                rotationErrorRad(sols[k].R_cam_world, c.R_cam_world) * 180.0 / kPi);
  }
}

TEST(P3P, EverySolutionReprojectsWithPositiveDepth) {
  constexpr int kConfigs = 20000;
  std::mt19937_64 rng(7);
  std::array<P3PSolution, 4> sols;
  double max_reproj = 0.0;
  int total = 0;
  for (int n = 0; n < kConfigs; ++n) {
    const Config c = randomConfig(rng);
    const int count = solveP3P(c.bearings_cam, c.points_world, sols);
    total += count;
    expectSolutionsConsistent(c, sols, count, &max_reproj);
    if (::testing::Test::HasFailure()) {
      std::printf("  first inconsistent configuration: #%d\n", n);
      break;
    }
  }
  std::printf("Reprojection: %d solutions from %d configs, max bearing error %.3g rad\n", total,
              kConfigs, max_reproj);
}

TEST(P3P, CollinearWorldPointsGiveNoBogusSolutions) {
  std::mt19937_64 rng(11);
  std::array<P3PSolution, 4> sols;
  for (int n = 0; n < 1000; ++n) {
    Config c = randomConfig(rng);
    // Put the third point on the line through the first two (also exactly in the middle).
    const double f = n % 2 == 0 ? 0.5 : 1.7;
    c.points_world[2] = c.points_world[0] + f * (c.points_world[1] - c.points_world[0]);
    computeBearings(c);
    const int count = solveP3P(c.bearings_cam, c.points_world, sols);
    ASSERT_GE(count, 0);
    ASSERT_LE(count, 4);
    expectSolutionsConsistent(c, sols, count);
  }
  // Coincident points as well.
  Config c = randomConfig(rng);
  c.points_world[1] = c.points_world[0];
  computeBearings(c);
  EXPECT_EQ(solveP3P(c.bearings_cam, c.points_world, sols), 0);
}

TEST(P3P, NonFiniteInputGivesNoSolutions) {
  std::mt19937_64 rng(13);
  Config c = randomConfig(rng);
  c.bearings_cam[1] = Eigen::Vector3d(std::nan(""), 0.0, 1.0);
  std::array<P3PSolution, 4> sols;
  EXPECT_EQ(solveP3P(c.bearings_cam, c.points_world, sols), 0);
}

TEST(P3P, SolverDoesNotAllocate) {
  std::mt19937_64 rng(17);
  std::array<Config, 64> configs;
  for (auto& c : configs) c = randomConfig(rng);
  std::array<P3PSolution, 4> sols;
  int total = 0;
  g_allocations = 0;
  g_counting = true;
  for (const auto& c : configs) total += solveP3P(c.bearings_cam, c.points_world, sols);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_GT(total, 0);
}

}  // namespace
}  // namespace ssl::geometry
