// Synthetic sequences for the tracker tests: a camera on a moving vehicle looking at a target,
// landmarks by projection (noise, misses, false landmarks, role errors), IMU-like motion deltas.
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "geometry/camera_model.hpp"
#include "geometry/landmark_pose.hpp"
#include "geometry/outline_ellipse.hpp"
#include "target/landmark.hpp"
#include "target/target.hpp"
#include "tracking/motion_delta.hpp"
#include "tracking/particle_filter.hpp"

namespace ssl::tracking::testing {

inline constexpr double kDeg = 3.14159265358979323846 / 180.0;

// 640x480 pinhole, f = 500 px (65 degrees horizontal field of view), no distortion.
inline geometry::CameraModel testCamera() {
  const geometry::CameraIntrinsics in{640, 480, 500.0, 500.0, 319.5, 239.5};
  return geometry::CameraModel::create(in, geometry::DistortionModel::kNone, {}).value();
}

// Forward camera 0.4 m ahead of and 0.1 m above the vehicle origin, looking along x.
inline Eigen::Isometry3d forwardCamera() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Matrix3d R;
  R << 0, 0, 1,  //
      1, 0, 0,   //
      0, 1, 0;
  T.linear() = R;
  T.translation() = Eigen::Vector3d(0.4, 0.0, -0.1);
  return T;
}

// Vehicle pose in a world frame (x north, y east, z down) from position and yaw/pitch/roll.
inline Eigen::Isometry3d vehiclePose(const Eigen::Vector3d& p_world, double yaw_rad,
                                     double pitch_rad = 0.0, double roll_rad = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  T.translation() = p_world;
  return T;
}

// A vertical sheet at p_world whose printed face looks along -facing_yaw (towards a vehicle
// on heading facing_yaw), target y down = world z, tilted by extra_yaw about the vertical.
inline Eigen::Isometry3d targetPose(const Eigen::Vector3d& p_world, double facing_yaw_rad,
                                    double extra_yaw_rad = 0.0) {
  // Target axes in the world: z (into the sheet) = the vehicle's forward direction at
  // heading facing_yaw; y = down; x = y cross z.
  const double a = facing_yaw_rad + extra_yaw_rad;
  const Eigen::Vector3d z(std::cos(a), std::sin(a), 0.0);
  const Eigen::Vector3d y(0.0, 0.0, 1.0);
  Eigen::Matrix3d R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = p_world;
  return T;
}

struct DetectionModel {
  double centre_sigma_px = 0.5;
  double radius_log_sigma = 0.05;
  double miss_probability = 0.0;
  int false_per_frame = 0;
  double role_unknown_probability = 0.1;
  double role_wrong_probability = 0.02;
  double min_radius_px = 4.0;
  double max_view_angle_rad = 70.0 * kDeg;
  // > 0: landmarks carry an outline (minor axis and angle), the true projected outline with
  // its axes matrix perturbed by this relative sigma per entry; 0: radius only, as before.
  double outline_rel_sigma = 0.0;
};

struct TruthPattern {
  bool visible = false;  // detectable: in the image, large enough, facing the camera
  Eigen::Vector2d px = Eigen::Vector2d::Zero();
  double radius_px = 0.0;
  Eigen::Matrix2d axes = Eigen::Matrix2d::Zero();  // the projected outline (outline_ellipse.hpp)
};

// One frame's record.
struct FrameRecord {
  double t_s = 0.0;
  TrackStatus status = TrackStatus::kNoTarget;
  bool target_present = false;
  int num_visible = 0;    // patterns detectable in truth
  int num_landmarks = 0;  // landmarks given to the filter (true + false)
  int landmark_case = 0;
  double position_error_m = 0.0;
  double range_m = 0.0;        // true range (vehicle origin to target origin)
  double range_error_m = 0.0;  // estimated minus true range
  double rotation_error_rad = 0.0;
  Eigen::Vector3d rotation_error_target = Eigen::Vector3d::Zero();  // rotation vector, target frame
  double lateral_error_m = 0.0;                                     // world y error
  Eigen::Vector3d estimate_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d truth_world = Eigen::Vector3d::Zero();
  // ROI check, on the estimate after predict() and before update(): every visible pattern
  // inside the 100x100 ROI centred on its hint.
  bool roi_checked = false;
  bool roi_all_inside = false;
  double roi_max_offset_px = 0.0;
  double confidence = 0.0;
  int num_supported = 0;
  std::array<double, 3> roi_sigma_px{};  // after the update
  int initialisations = 0;               // the filter's counters after this frame
  int reinitialisations = 0;
};

// Drives a ParticleFilter through a scripted sequence at a fixed frame rate.
class Scene {
 public:
  using PoseAt = std::function<Eigen::Isometry3d(double t_s)>;
  using PresentAt = std::function<bool(double t_s)>;

  Scene(const TrackerConfig& config, const DetectionModel& det, std::uint64_t seed)
      : camera_(testCamera()),
        target_(TargetGeometry::defaultA3()),
        T_vehicle_cam_(forwardCamera()),
        det_(det),
        rng_(seed),
        filter_(ParticleFilter::create(config, camera_, target_, T_vehicle_cam_).value()) {}

  // Runs [0, duration_s] at rate_hz. Motion deltas come from the true vehicle poses with
  // noise: attitude change error rotation_noise_rad per axis, translation error
  // translation_noise_m + 5% of the displacement per axis; the reported sigmas match.
  std::vector<FrameRecord> run(double duration_s, double rate_hz, const PoseAt& vehicle_at,
                               const PoseAt& target_at, const PresentAt& present_at) {
    std::vector<FrameRecord> out;
    const double dt = 1.0 / rate_hz;
    const int frames = static_cast<int>(std::lround(duration_s * rate_hz)) + 1;
    std::normal_distribution<double> n01(0.0, 1.0);
    Eigen::Isometry3d T_wv_prev = vehicle_at(0.0);
    for (int f = 0; f < frames; ++f) {
      const double t = f * dt;
      const Eigen::Isometry3d T_wv = vehicle_at(t);
      if (f > 0) {
        MotionDelta m;
        m.dt_s = dt;
        const Eigen::Isometry3d T_pc = T_wv_prev.inverse() * T_wv;
        const Eigen::Vector3d dtheta =
            rotation_noise_rad * Eigen::Vector3d(n01(rng_), n01(rng_), n01(rng_));
        const Eigen::Vector3d t_true = T_pc.translation();
        const Eigen::Vector3d t_sigma =
            (translation_noise_m + 0.05 * t_true.cwiseAbs().array()).matrix();
        m.q_prev_curr = Eigen::Quaterniond(T_pc.linear()) *
                        Eigen::Quaterniond(Eigen::AngleAxisd(
                            dtheta.norm(), dtheta.norm() > 0 ? Eigen::Vector3d(dtheta.normalized())
                                                             : Eigen::Vector3d::UnitX()));
        m.t_prev_curr_m =
            t_true + t_sigma.cwiseProduct(Eigen::Vector3d(n01(rng_), n01(rng_), n01(rng_)));
        m.rotation_sigma_rad = rotation_noise_rad;
        m.translation_sigma_m = t_sigma;
        if (!filter_.predict(m).ok()) ++call_errors;
      }
      T_wv_prev = T_wv;

      FrameRecord r;
      r.t_s = t;
      r.target_present = present_at(t);
      const Eigen::Isometry3d T_wt = target_at(t);
      const Eigen::Isometry3d T_vt = T_wv.inverse() * T_wt;
      const Eigen::Isometry3d T_ct = T_vehicle_cam_.inverse() * T_vt;
      std::array<TruthPattern, 3> truth = project(T_ct);
      if (!r.target_present) truth = {};
      for (const auto& p : truth) r.num_visible += p.visible ? 1 : 0;

      // ROI hints for this frame: the estimate after prediction, before the update.
      const TrackEstimate pre = filter_.estimate();
      if (pre.status == TrackStatus::kTracking && r.num_visible > 0) {
        r.roi_checked = true;
        r.roi_all_inside = true;
        for (std::size_t i = 0; i < 3; ++i) {
          if (!truth[i].visible) continue;
          const RoiHint& h = pre.roi[i];
          const double off = h.in_image ? (h.centre_px - truth[i].px).cwiseAbs().maxCoeff() : 1e9;
          r.roi_max_offset_px = std::max(r.roi_max_offset_px, off);
          if (off > 50.0) r.roi_all_inside = false;
        }
      }

      LandmarkList lm = detect(truth);
      r.num_landmarks = lm.count;
      geometry::PoseEstimate pose;
      if (!geometry::estimatePose(camera_, target_, lm, pose).ok()) ++pose_errors;
      r.landmark_case = pose.landmark_case;
      const auto t_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
      if (!filter_.update(t_ns, lm, pose).ok()) ++call_errors;
      const TrackEstimate e = filter_.estimate();
      r.status = e.status;
      r.range_m = T_vt.translation().norm();
      r.range_error_m = e.t_vehicle_target_m.norm() - r.range_m;
      r.position_error_m = (e.t_vehicle_target_m - T_vt.translation()).norm();
      r.rotation_error_rad = e.q_vehicle_target.angularDistance(Eigen::Quaterniond(T_vt.linear()));
      {
        const Eigen::AngleAxisd d(Eigen::Quaterniond(T_vt.linear()).conjugate() *
                                  e.q_vehicle_target);
        r.rotation_error_target = d.angle() * d.axis();
      }
      r.estimate_world = T_wv * e.t_vehicle_target_m;
      r.truth_world = T_wt.translation();
      r.lateral_error_m = r.estimate_world.y() - r.truth_world.y();
      r.confidence = e.confidence;
      r.initialisations = static_cast<int>(filter_.counters().initialisations);
      r.reinitialisations = static_cast<int>(filter_.counters().reinitialisations);
      for (std::size_t i = 0; i < 3; ++i) r.roi_sigma_px[i] = e.roi[i].sigma_px;
      r.num_supported = e.num_supported;
      out.push_back(r);
    }
    return out;
  }

  std::array<TruthPattern, 3> project(const Eigen::Isometry3d& T_cam_target) const {
    std::array<TruthPattern, 3> out{};
    const Eigen::Vector3d z_cam = T_cam_target.linear().col(2);
    for (std::size_t i = 0; i < 3; ++i) {
      const Pattern& p = target_.patterns[i];
      const Eigen::Vector3d c = T_cam_target * Eigen::Vector3d(p.centre_m.x(), p.centre_m.y(), 0);
      if (c.z() <= 0.1) continue;
      const auto px = camera_.project(c);
      if (!px) continue;
      out[i].px = *px;
      out[i].radius_px = 500.0 * p.radius_m / c.z();
      if (const auto e = geometry::predictOutline(
              camera_, T_cam_target.linear(), T_cam_target.translation(),
              Eigen::Vector3d(p.centre_m.x(), p.centre_m.y(), 0.0), p.radius_m)) {
        out[i].axes = e->axes;
      }
      const bool in_image = px->x() >= 3 && px->x() <= 636 && px->y() >= 3 && px->y() <= 476;
      const bool facing = z_cam.dot(c.normalized()) > std::cos(det_.max_view_angle_rad);
      out[i].visible = in_image && facing && out[i].radius_px >= det_.min_radius_px;
    }
    return out;
  }

  LandmarkList detect(const std::array<TruthPattern, 3>& truth) {
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::normal_distribution<double> n01(0.0, 1.0);
    std::vector<Landmark> all;
    for (std::size_t i = 0; i < 3; ++i) {
      if (!truth[i].visible || u01(rng_) < det_.miss_probability) continue;
      Landmark l;
      l.x = static_cast<float>(truth[i].px.x() + det_.centre_sigma_px * n01(rng_));
      l.y = static_cast<float>(truth[i].px.y() + det_.centre_sigma_px * n01(rng_));
      l.radius_px =
          static_cast<float>(truth[i].radius_px * std::exp(det_.radius_log_sigma * n01(rng_)));
      l.score = static_cast<float>(0.5 + 0.4 * u01(rng_));
      if (det_.outline_rel_sigma > 0.0 && truth[i].axes.norm() > 0.0) {
        const double s = det_.outline_rel_sigma * truth[i].radius_px;
        Eigen::Matrix2d a = truth[i].axes;
        const double off = s * n01(rng_);
        a(0, 0) += s * n01(rng_);
        a(1, 1) += s * n01(rng_);
        a(0, 1) += off;
        a(1, 0) += off;
        const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(a);
        const double major = std::max(eig.eigenvalues()(1), 1e-3);
        const double minor = std::clamp(eig.eigenvalues()(0), 1e-3, major);
        const Eigen::Vector2d dir = eig.eigenvectors().col(1);
        double angle = std::atan2(dir.y(), dir.x());
        if (angle < 0.0) angle += std::numbers::pi;
        if (angle >= std::numbers::pi) angle -= std::numbers::pi;
        l.radius_px = static_cast<float>(major * std::exp(det_.radius_log_sigma * n01(rng_)));
        l.minor_px = static_cast<float>(minor * double{l.radius_px} / major);
        l.axis_angle_rad = static_cast<float>(angle);
      }
      const bool large = target_.patterns[i].role == PatternRole::kLarge;
      const double r = u01(rng_);
      if (r < det_.role_unknown_probability) {
        l.role = LandmarkRole::kUnknown;
      } else if (r < det_.role_unknown_probability + det_.role_wrong_probability) {
        l.role = large ? LandmarkRole::kSmall : LandmarkRole::kLarge;
      } else {
        l.role = large ? LandmarkRole::kLarge : LandmarkRole::kSmall;
      }
      all.push_back(l);
    }
    for (int k = 0; k < det_.false_per_frame; ++k) {
      Landmark l;
      l.x = static_cast<float>(5.0 + 630.0 * u01(rng_));
      l.y = static_cast<float>(5.0 + 470.0 * u01(rng_));
      l.radius_px = static_cast<float>(4.0 * std::exp(std::log(10.0) * u01(rng_)));
      l.score = static_cast<float>(0.2 + 0.7 * u01(rng_));
      const double r = u01(rng_);
      l.role = r < 1.0 / 3 ? LandmarkRole::kUnknown
                           : (r < 2.0 / 3 ? LandmarkRole::kLarge : LandmarkRole::kSmall);
      all.push_back(l);
    }
    std::shuffle(all.begin(), all.end(), rng_);  // the filter must not rely on the order
    LandmarkList lm;
    for (const Landmark& l : all) lm.push(l);
    return lm;
  }

  ParticleFilter& filter() { return filter_; }
  const geometry::CameraModel& camera() const { return camera_; }
  const TargetGeometry& target() const { return target_; }

  // predict()/update() calls that returned an error (a test expects 0), and estimatePose
  // failures (legitimate for odd landmark sets; the pose is then empty).
  int call_errors = 0;
  int pose_errors = 0;
  double rotation_noise_rad = 0.2 * kDeg;
  double translation_noise_m = 0.01;

 private:
  geometry::CameraModel camera_;
  TargetGeometry target_;
  Eigen::Isometry3d T_vehicle_cam_;
  DetectionModel det_;
  std::mt19937_64 rng_;
  ParticleFilter filter_;
};

}  // namespace ssl::tracking::testing
