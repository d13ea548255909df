// ParticleFilter: creation errors, the exact motion model, initialisation, determinism,
// resampling, loss timing, the estimate, and input checks.
#include "tracking/particle_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>

#include "synthetic_scene.hpp"

namespace ssl::tracking {
namespace {

using testing::forwardCamera;
using testing::kDeg;
using testing::testCamera;

constexpr std::int64_t kFrameNs = 100'000'000;

MotionDelta stillFor(double dt_s) {
  MotionDelta m;
  m.dt_s = dt_s;
  return m;
}

// A target 3 m ahead of the camera, facing it, seen head-on, and its landmarks.
struct Fixture {
  geometry::CameraModel camera = testCamera();
  TargetGeometry target = TargetGeometry::defaultA3();
  Eigen::Isometry3d T_vehicle_cam = forwardCamera();
  Eigen::Isometry3d T_vehicle_target = Eigen::Isometry3d::Identity();

  Fixture() {
    Eigen::Matrix3d R;
    R.col(0) = Eigen::Vector3d(0, 1, 0);
    R.col(1) = Eigen::Vector3d(0, 0, 1);
    R.col(2) = Eigen::Vector3d(1, 0, 0);
    T_vehicle_target.linear() = R;
    T_vehicle_target.translation() = Eigen::Vector3d(3.4, 0.1, -0.05);
  }

  LandmarkList landmarks(int count = 3, const Eigen::Isometry3d* T_vt = nullptr) const {
    const Eigen::Isometry3d T_ct = T_vehicle_cam.inverse() * (T_vt ? *T_vt : T_vehicle_target);
    LandmarkList lm;
    for (int i = 0; i < count; ++i) {
      const Pattern& p = target.patterns[static_cast<std::size_t>(i)];
      const Eigen::Vector3d c = T_ct * Eigen::Vector3d(p.centre_m.x(), p.centre_m.y(), 0);
      const Eigen::Vector2d px = camera.project(c).value();
      Landmark l;
      l.x = static_cast<float>(px.x());
      l.y = static_cast<float>(px.y());
      l.radius_px = static_cast<float>(500.0 * p.radius_m / c.z());
      l.score = 0.9F - 0.1F * static_cast<float>(i);
      l.role = p.role == PatternRole::kLarge ? LandmarkRole::kLarge : LandmarkRole::kSmall;
      lm.push(l);
    }
    return lm;
  }
  geometry::PoseEstimate pose(const LandmarkList& lm) const {
    geometry::PoseEstimate e;
    EXPECT_TRUE(geometry::estimatePose(camera, target, lm, e).ok());
    return e;
  }
  ParticleFilter filter(const TrackerConfig& config = TrackerConfig{}) const {
    auto f = ParticleFilter::create(config, camera, target, T_vehicle_cam);
    EXPECT_TRUE(f) << (f ? "" : f.error().message);
    return std::move(*f);
  }
};

TEST(ParticleFilter, CreateNamesTheBadInput) {
  const Fixture fx;
  TrackerConfig bad;
  bad.num_particles = -5;
  auto f = ParticleFilter::create(bad, fx.camera, fx.target, fx.T_vehicle_cam);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().message.rfind("tracker config: num_particles", 0), 0U) << f.error().message;
  Eigen::Isometry3d skew = fx.T_vehicle_cam;
  skew.linear()(0, 1) += 0.1;
  f = ParticleFilter::create(TrackerConfig{}, fx.camera, fx.target, skew);
  ASSERT_FALSE(f);
  EXPECT_NE(f.error().message.find("T_vehicle_cam"), std::string::npos) << f.error().message;
}

TEST(ParticleFilter, NoTargetUntilLandmarksThenTentativeThenTracking) {
  const Fixture fx;
  ParticleFilter pf = fx.filter();
  EXPECT_EQ(pf.estimate().status, TrackStatus::kNoTarget);
  ASSERT_TRUE(pf.update(0, LandmarkList{}, geometry::PoseEstimate{}).ok());
  EXPECT_EQ(pf.status(), TrackStatus::kNoTarget);
  const LandmarkList lm = fx.landmarks();
  const geometry::PoseEstimate pose = fx.pose(lm);
  ASSERT_EQ(pose.landmark_case, 3);
  std::int64_t t = kFrameNs;
  ASSERT_TRUE(pf.update(t, lm, pose).ok());
  EXPECT_EQ(pf.status(), TrackStatus::kTentative);
  EXPECT_EQ(pf.counters().initialisations, 1U);
  for (int i = 0; i < TrackerConfig{}.confirm_updates; ++i) {
    ASSERT_TRUE(pf.predict(stillFor(0.1)).ok());
    t += kFrameNs;
    ASSERT_TRUE(pf.update(t, lm, pose).ok());
  }
  EXPECT_EQ(pf.status(), TrackStatus::kTracking);
  const TrackEstimate e = pf.estimate();
  EXPECT_EQ(e.num_supported, 3);
  EXPECT_LT((e.t_vehicle_target_m - fx.T_vehicle_target.translation()).norm(), 0.03);
  // Head-on, the tilt is only second-order observable (the P3P roots either way merge):
  // a few degrees after four frames.
  EXPECT_LT(e.q_vehicle_target.angularDistance(Eigen::Quaterniond(fx.T_vehicle_target.linear())),
            10.0 * kDeg);
  EXPECT_GT(e.confidence, 0.5);
  EXPECT_EQ(e.t_ns, t);
  // ROI hints at the landmarks, in TargetGeometry order.
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(e.roi[i].in_image);
    EXPECT_EQ(e.roi[i].role, fx.target.patterns[i].role);
    EXPECT_LT(
        (e.roi[i].centre_px - Eigen::Vector2d(lm[static_cast<int>(i)].x, lm[static_cast<int>(i)].y))
            .norm(),
        2.0);
    EXPECT_NEAR(e.roi[i].radius_px, lm[static_cast<int>(i)].radius_px,
                0.1 * double{lm[static_cast<int>(i)].radius_px});
  }
  // Covariance: symmetric, positive semi-definite.
  EXPECT_TRUE(e.covariance.isApprox(e.covariance.transpose(), 1e-12));
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(e.covariance);
  EXPECT_GE(es.eigenvalues().minCoeff(), -1e-12);
}

// With every noise off, predict() is the exact rigid motion X_curr = T_prev_curr^-1 X_prev.
TEST(ParticleFilter, PredictAppliesTheVehicleMotionExactly) {
  const Fixture fx;
  TrackerConfig config;
  config.target_position_walk_m_per_sqrt_s = 0.0;
  config.target_manoeuvre_walk_m_per_sqrt_s = 0.0;
  config.target_rotation_walk_rad_per_sqrt_s = 0.0;
  ParticleFilter pf = fx.filter(config);
  const LandmarkList lm = fx.landmarks();
  ASSERT_TRUE(pf.update(0, lm, fx.pose(lm)).ok());
  const std::vector<Particle> before(pf.particles().begin(), pf.particles().end());
  MotionDelta m;
  m.dt_s = 0.1;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.1, Eigen::Vector3d(0.2, -0.3, 1.0).normalized()));
  m.q_prev_curr = q;
  m.t_prev_curr_m = Eigen::Vector3d(0.2, -0.05, 0.03);
  ASSERT_TRUE(pf.predict(m).ok());
  Eigen::Isometry3d T_pc = Eigen::Isometry3d::Identity();
  T_pc.linear() = q.toRotationMatrix();
  T_pc.translation() = m.t_prev_curr_m;
  for (std::size_t k = 0; k < before.size(); ++k) {
    Eigen::Isometry3d T_pt = Eigen::Isometry3d::Identity();
    T_pt.linear() = before[k].q_vehicle_target.toRotationMatrix();
    T_pt.translation() = before[k].t_vehicle_target_m;
    const Eigen::Isometry3d T_ct = T_pc.inverse() * T_pt;
    const Particle& p = pf.particles()[k];
    ASSERT_LT((p.t_vehicle_target_m - T_ct.translation()).norm(), 1e-12);
    ASSERT_LT(p.q_vehicle_target.angularDistance(Eigen::Quaterniond(T_ct.linear())), 1e-9);
  }
  // The noise terms spread the particles by about their sigmas.
  ParticleFilter noisy = fx.filter();
  ASSERT_TRUE(noisy.update(0, lm, fx.pose(lm)).ok());
  const std::vector<Particle> b2(noisy.particles().begin(), noisy.particles().end());
  MotionDelta still;
  still.dt_s = 0.1;
  still.translation_sigma_m = Eigen::Vector3d(0.05, 0.0, 0.0);
  ASSERT_TRUE(noisy.predict(still).ok());
  double sq = 0.0;
  for (std::size_t k = 0; k < b2.size(); ++k) {
    sq += std::pow(noisy.particles()[k].t_vehicle_target_m.x() - b2[k].t_vehicle_target_m.x(), 2);
  }
  // x: 0.05 (vehicle) with the walk: 0.9 (0.03^2) + 0.1 (0.3^2) per s, times 0.1 s.
  const double expected = std::sqrt(0.05 * 0.05 + 0.1 * (0.9 * 0.03 * 0.03 + 0.1 * 0.3 * 0.3));
  EXPECT_NEAR(std::sqrt(sq / static_cast<double>(b2.size())), expected, 0.1 * expected);
}

TEST(ParticleFilter, RejectsBadInputAndCountsIt) {
  const Fixture fx;
  ParticleFilter pf = fx.filter();
  const LandmarkList lm = fx.landmarks();
  ASSERT_TRUE(pf.update(5 * kFrameNs, lm, fx.pose(lm)).ok());
  const std::vector<Particle> before(pf.particles().begin(), pf.particles().end());
  MotionDelta m;
  m.dt_s = -0.1;
  EXPECT_FALSE(pf.predict(m).ok());
  m.dt_s = 0.1;
  m.q_prev_curr.coeffs() *= 1.1;  // not a unit quaternion
  EXPECT_FALSE(pf.predict(m).ok());
  m.q_prev_curr = Eigen::Quaterniond::Identity();
  m.translation_sigma_m.y() = std::nan("");
  EXPECT_FALSE(pf.predict(m).ok());
  EXPECT_EQ(pf.counters().rejected_motions, 3U);
  for (std::size_t k = 0; k < before.size(); ++k) {
    ASSERT_EQ(pf.particles()[k].t_vehicle_target_m, before[k].t_vehicle_target_m);
  }
  EXPECT_FALSE(pf.update(4 * kFrameNs, lm, fx.pose(lm)).ok());  // time going backwards
  EXPECT_EQ(pf.counters().rejected_updates, 1U);
  LandmarkList with_nan = lm;
  Landmark broken;
  broken.x = std::nanf("");
  with_nan.push(broken);
  EXPECT_TRUE(pf.update(6 * kFrameNs, with_nan, fx.pose(lm)).ok());
  EXPECT_EQ(pf.counters().rejected_landmarks, 1U);
}

TEST(ParticleFilter, SameSeedSameParticlesOtherSeedOthers) {
  const Fixture fx;
  TrackerConfig config;
  ParticleFilter a = fx.filter(config);
  ParticleFilter b = fx.filter(config);
  config.seed = 2;
  ParticleFilter c = fx.filter(config);
  MotionDelta m;
  m.dt_s = 0.1;
  m.rotation_sigma_rad = 0.003;
  m.translation_sigma_m = Eigen::Vector3d::Constant(0.01);
  const LandmarkList lm = fx.landmarks();
  const geometry::PoseEstimate pose = fx.pose(lm);
  for (int i = 0; i < 10; ++i) {
    for (ParticleFilter* pf : {&a, &b, &c}) {
      ASSERT_TRUE(pf->predict(m).ok());
      ASSERT_TRUE(pf->update(i * kFrameNs, i % 3 == 2 ? LandmarkList{} : lm, pose).ok());
    }
  }
  int differ = 0;
  for (std::size_t k = 0; k < a.particles().size(); ++k) {
    ASSERT_EQ(a.particles()[k].t_vehicle_target_m, b.particles()[k].t_vehicle_target_m);
    ASSERT_EQ(a.particles()[k].q_vehicle_target.coeffs(),
              b.particles()[k].q_vehicle_target.coeffs());
    ASSERT_EQ(a.weights()[k], b.weights()[k]);
    differ += a.particles()[k].t_vehicle_target_m != c.particles()[k].t_vehicle_target_m ? 1 : 0;
  }
  EXPECT_GT(differ, 900);
}

// Loss: declared at the first update at least loss_timeout_s after the last support; zero
// landmarks is a valid frame. Then the next landmarks start a new (tentative) track.
TEST(ParticleFilter, LossAfterTheTimeoutThenNewTrack) {
  const Fixture fx;
  const TrackerConfig config;
  ParticleFilter pf = fx.filter(config);
  const LandmarkList lm = fx.landmarks();
  const geometry::PoseEstimate pose = fx.pose(lm);
  std::int64_t t = 0;
  for (int i = 0; i < 5; ++i, t += kFrameNs) {
    ASSERT_TRUE(pf.predict(stillFor(0.1)).ok());
    ASSERT_TRUE(pf.update(t, lm, pose).ok());
  }
  ASSERT_EQ(pf.status(), TrackStatus::kTracking);
  const std::int64_t last_support = t - kFrameNs;
  const auto timeout_ns = static_cast<std::int64_t>(config.loss_timeout_s * 1e9);
  for (; t < last_support + timeout_ns; t += kFrameNs) {
    ASSERT_TRUE(pf.predict(stillFor(0.1)).ok());
    ASSERT_TRUE(pf.update(t, LandmarkList{}, geometry::PoseEstimate{}).ok());
    ASSERT_EQ(pf.status(), TrackStatus::kTracking) << static_cast<double>(t - last_support) * 1e-9;
    const TrackEstimate e = pf.estimate();
    EXPECT_NEAR(e.time_since_support_s, static_cast<double>(t - last_support) * 1e-9, 1e-9);
    EXPECT_EQ(e.num_supported, 0);
  }
  ASSERT_TRUE(pf.update(t, LandmarkList{}, geometry::PoseEstimate{}).ok());
  EXPECT_EQ(pf.status(), TrackStatus::kLost);
  EXPECT_EQ(pf.counters().losses, 1U);
  EXPECT_EQ(pf.estimate().confidence, 0.0);
  ASSERT_TRUE(pf.update(t + kFrameNs, lm, pose).ok());
  EXPECT_EQ(pf.status(), TrackStatus::kTentative);
  EXPECT_EQ(pf.counters().initialisations, 2U);
  pf.reset();
  EXPECT_EQ(pf.status(), TrackStatus::kNoTarget);
}

// A lone large landmark (case 1): every particle explains it with some pattern on its
// bearing, a quarter of them with a small one (the role is evidence, not truth).
TEST(ParticleFilter, BearingInitialisationExplainsTheLandmark) {
  const Fixture fx;
  ParticleFilter pf = fx.filter();
  const LandmarkList lm = fx.landmarks(1);
  const geometry::PoseEstimate pose = fx.pose(lm);
  ASSERT_EQ(pose.landmark_case, 1);
  ASSERT_TRUE(pf.update(0, lm, pose).ok());
  ASSERT_EQ(pf.counters().initialisations, 1U);
  // After the update the weights favour the large-pattern hypothesis (the role says so).
  double w_large = 0.0;
  ProjectedTarget pt;
  for (std::size_t k = 0; k < pf.particles().size(); ++k) {
    const Particle& p = pf.particles()[k];
    pf.projector().project(p.q_vehicle_target, p.t_vehicle_target_m, pt);
    if ((pt[0].centre_px - Eigen::Vector2d(lm[0].x, lm[0].y)).norm() < 5.0)
      w_large += pf.weights()[k];
  }
  EXPECT_GT(w_large, 0.9);
  const TrackEstimate e = pf.estimate();
  // Range from the radius, to ~5%; the roll about the line of sight is unknown, so the
  // target origin is anywhere on a 0.104 m circle about the large pattern.
  EXPECT_NEAR(e.range_m, fx.T_vehicle_target.translation().norm(), 0.2);
  EXPECT_EQ(e.num_supported, 1);
}

}  // namespace
}  // namespace ssl::tracking
