// Target pose from landmarks: P3P with radius-checked candidates, or range from radii.
#include "geometry/landmark_pose.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>

#include "geometry/outline_ellipse.hpp"
#include "geometry/p3p.hpp"
#include "geometry/pose_refinement.hpp"

namespace ssl::geometry {
namespace {

// Centre noise of the detector (px): the radius measurement error scales with 1 / radius.
constexpr double kRadiusNoisePx = 0.5;
// Relative range error floors: the full pose (case 3) knows the tilt, a single radius does
// not (the outer radius shrinks along the tilt axis), hence the larger floor there.
constexpr double kPoseRelativeFloor = 0.02;
constexpr double kRadiusRelativeFloor = 0.03;
// Relative sigma of the range from the angular separation of two patterns: the separation
// shrinks as cos(tilt) about the axis normal to the baseline, and the tilt is unknown.
constexpr double kSeparationRelativeSigma = 0.15;
// Refined candidates closer than this are the same minimum (far below distinct P3P roots).
constexpr double kSamePoseRad = 1e-4;
constexpr double kSamePoseRelative = 1e-5;
// Case 2: two circle sections further apart than this are not one plane.
constexpr double kMaxPlaneDisagreementRad = 25.0 * std::numbers::pi / 180.0;

struct TargetIndices {
  int large = -1;
  std::array<int, 2> small{-1, -1};
  int num_small = 0;
};

TargetIndices findPatterns(const TargetGeometry& target) {
  TargetIndices idx;
  for (std::size_t i = 0; i < target.patterns.size(); ++i) {
    const int ii = static_cast<int>(i);
    if (target.patterns[i].role == PatternRole::kLarge) {
      if (idx.large < 0) idx.large = ii;
    } else if (idx.num_small < 2) {
      idx.small[static_cast<std::size_t>(idx.num_small++)] = ii;
    }
  }
  return idx;
}

const Pattern& patternAt(const TargetGeometry& target, int i) {
  return target.patterns[static_cast<std::size_t>(i)];
}

Eigen::Vector3d centreOf(const Pattern& p) { return {p.centre_m.x(), p.centre_m.y(), 0.0}; }

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Range and bearing from one landmark's angular radius, for a pattern of radius radius_m.
struct RadiusRange {
  Eigen::Vector3d bearing_cam = Eigen::Vector3d::Zero();
  double range_m = 0.0;
  double sigma_m = 0.0;
};

std::optional<RadiusRange> rangeFromRadius(const CameraModel& camera, const Landmark& l,
                                           double radius_m) {
  const double x = l.x;
  const double y = l.y;
  const double r = l.radius_px;
  if (!(r > 0.0)) return std::nullopt;
  const auto c = camera.unproject({x, y});
  const auto cx = camera.unproject({x + r, y});
  const auto cy = camera.unproject({x, y + r});
  if (!c || !cx || !cy) return std::nullopt;
  // The mean of the two directions evens out a different fx and fy (and part of the tilt).
  const double alpha_rad = 0.5 * (angleBetween(*c, *cx) + angleBetween(*c, *cy));
  if (!(alpha_rad > 0.0)) return std::nullopt;
  RadiusRange rr;
  rr.bearing_cam = *c;
  rr.range_m = radius_m / std::tan(alpha_rad);
  rr.sigma_m = rr.range_m * (kRadiusNoisePx / r + kRadiusRelativeFloor);
  return rr;
}

double roleRadius(const TargetGeometry& target, const TargetIndices& idx, LandmarkRole role) {
  if (role == LandmarkRole::kSmall && idx.num_small > 0)
    return patternAt(target, idx.small[0]).radius_m;
  // kUnknown: assumed large, the pattern the detector finds first and farthest away.
  return patternAt(target, idx.large).radius_m;
}

Status singleLandmark(const CameraModel& camera, const TargetGeometry& target,
                      const TargetIndices& idx, const Landmark& l, PoseEstimate& out) {
  const auto rr = rangeFromRadius(camera, l, roleRadius(target, idx, l.role));
  if (!rr) return Error{"estimatePose: landmark radius or bearing cannot be measured"};
  out.landmark_case = 1;
  out.bearing_cam = rr->bearing_cam;
  out.range_m = rr->range_m;
  out.range_sigma_m = rr->sigma_m;
  out.circle_role = l.role == LandmarkRole::kSmall ? PatternRole::kSmall : PatternRole::kLarge;
  if (l.minor_px > 0.0F && !circlePoses(camera, l, roleRadius(target, idx, l.role), out.circle)) {
    out.circle = CirclePoses{};  // no outline pose; range and bearing stand
  }
  return Status::okStatus();
}

// Scores the pose X_cam = R X_target + t against the landmarks lm[i] of the patterns
// pattern_idx[i] and adds it to out.candidates[n++], unless a pattern leaves the camera model
// or the refinement took it to a candidate already there (the same minimum).
void addCandidate(const CameraModel& camera, const TargetGeometry& target,
                  std::span<const int> pattern_idx, std::span<const Landmark* const> lm,
                  const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                  const RefinementResult& refined, PoseEstimate& out, int& n) {
  if (n >= static_cast<int>(out.candidates.size())) return;
  double reproj_px = 0.0;
  double radius_err = 0.0;
  double shape_err = 0.0;
  int num_radii = 0;
  for (std::size_t i = 0; i < pattern_idx.size(); ++i) {
    const Pattern& pat = patternAt(target, pattern_idx[i]);
    const auto ell = predictOutline(camera, R, t, centreOf(pat), pat.radius_m);
    if (!ell) return;
    reproj_px += (ell->centre_px - Eigen::Vector2d(lm[i]->x, lm[i]->y)).norm();
    if (lm[i]->radius_px > 0.0F) {
      radius_err += std::abs(double{lm[i]->radius_px} - ell->major_px) / ell->major_px;
      shape_err += outlineError(*lm[i], *ell);
      ++num_radii;
    }
  }
  const Eigen::Quaterniond q(R);
  for (int j = 0; j < n; ++j) {
    const PoseCandidate& o = out.candidates[static_cast<std::size_t>(j)];
    if (o.q_cam_target.angularDistance(q) < kSamePoseRad &&
        (o.t_cam_target - t).norm() < kSamePoseRelative * t.norm()) {
      return;
    }
  }
  PoseCandidate& c = out.candidates[static_cast<std::size_t>(n++)];
  c.q_cam_target = q.normalized();
  c.t_cam_target = t;
  c.refined = refined.ok;
  c.covariance = refined.covariance;
  const auto count = static_cast<double>(pattern_idx.size());
  c.reprojection_px = reproj_px / count;
  c.radius_error = num_radii > 0 ? radius_err / num_radii : 0.0;
  c.shape_error = num_radii > 0 ? shape_err / num_radii : 0.0;
  c.cost = c.reprojection_px + kShapeWeightPx * c.shape_error;
}

void sortCandidates(PoseEstimate& out, int n) {
  const auto first = out.candidates.begin();
  std::sort(first, first + n,
            [](const PoseCandidate& a, const PoseCandidate& b) { return a.cost < b.cost; });
  out.num_candidates = n;
}

// The rotation taking the target's +z to `normal` and the target-plane direction d_target to
// the direction of d_cam within the plane normal to `normal`.
std::optional<Eigen::Matrix3d> planeRotation(const Eigen::Vector3d& normal,
                                             const Eigen::Vector3d& d_cam,
                                             const Eigen::Vector3d& d_target) {
  const Eigen::Vector3d dc = d_cam - normal.dot(d_cam) * normal;
  if (dc.norm() < 1e-9 || d_target.norm() < 1e-9) return std::nullopt;
  const Eigen::Vector3d dcu = dc.normalized();
  const Eigen::Vector3d dtu = d_target.normalized();
  Eigen::Matrix3d B_cam;
  B_cam << dcu, normal.cross(dcu), normal;
  Eigen::Matrix3d B_target;
  B_target << dtu, Eigen::Vector3d::UnitZ().cross(dtu), Eigen::Vector3d::UnitZ();
  return B_cam * B_target.transpose();
}

// Case 2's full poses: each landmark's circle poses, paired section by section, give the
// plane (the mean normal) and the two centres the rotation about it; both assignments of
// the pattern seen. Leaves out.num_candidates 0 when an outline is missing or nothing holds.
void twoLandmarkPoses(const CameraModel& camera, const TargetGeometry& target,
                      const TargetIndices& idx, const Landmark& a, const Landmark& b,
                      const PoseOptions& options, PoseEstimate& out) {
  if (!(a.minor_px > 0.0F) || !(b.minor_px > 0.0F)) return;
  // (pattern of a, pattern of b): b is a small landmark, a the large or the other small one.
  std::array<std::array<int, 2>, 2> hyp{};
  if (a.role == LandmarkRole::kSmall) {
    hyp = {{{idx.small[0], idx.small[1]}, {idx.small[1], idx.small[0]}}};
  } else {
    hyp = {{{idx.large, idx.small[0]}, {idx.large, idx.small[1]}}};
  }
  const std::array<const Landmark*, 2> lm{&a, &b};
  int n = 0;
  for (const std::array<int, 2>& h : hyp) {
    const Pattern& pa = patternAt(target, h[0]);
    const Pattern& pb = patternAt(target, h[1]);
    CirclePoses ca;
    CirclePoses cb;
    if (!circlePoses(camera, a, pa.radius_m, ca) || !circlePoses(camera, b, pb.radius_m, cb)) {
      continue;
    }
    for (int i = 0; i < ca.count; ++i) {
      for (int j = 0; j < cb.count; ++j) {
        const CirclePose& sa = ca.solutions[static_cast<std::size_t>(i)];
        const CirclePose& sb = cb.solutions[static_cast<std::size_t>(j)];
        // Sections that disagree this much are not the same plane (the outlines are good to
        // a few degrees of normal: circle_pose_quality_test).
        if (sa.normal_cam.dot(sb.normal_cam) < std::cos(kMaxPlaneDisagreementRad)) continue;
        const Eigen::Vector3d normal = (sa.normal_cam + sb.normal_cam).normalized();
        const auto R0 =
            planeRotation(normal, sb.centre_cam - sa.centre_cam, centreOf(pb) - centreOf(pa));
        if (!R0) continue;
        Eigen::Matrix3d R = *R0;
        Eigen::Vector3d t =
            0.5 * (sa.centre_cam - R * centreOf(pa) + sb.centre_cam - R * centreOf(pb));
        RefinementResult refined;
        if (options.refine) {
          std::array<PatternObservation, 2> obs;
          obs[0] = {centreOf(pa), pa.radius_m, a};
          obs[1] = {centreOf(pb), pb.radius_m, b};
          refined =
              refinePose(camera, std::span<const PatternObservation>(obs), R, t, options.noise);
        }
        if (!(R.col(2).dot(t) > 0.0)) continue;
        addCandidate(camera, target, h, lm, R, t, refined, out, n);
      }
    }
  }
  if (n > 0) sortCandidates(out, n);
}

// Case 2. Returns false when neither radius nor separation gives a range.
bool twoLandmarks(const CameraModel& camera, const TargetGeometry& target, const TargetIndices& idx,
                  const Landmark& a, const Landmark& b, PoseEstimate& out) {
  const auto ba = camera.unproject({a.x, a.y});
  const auto bb = camera.unproject({b.x, b.y});
  if (!ba || !bb) return false;
  double sum_w = 0.0;
  double sum_wr = 0.0;
  for (const Landmark* l : {&a, &b}) {
    const auto rr = rangeFromRadius(camera, *l, roleRadius(target, idx, l->role));
    if (!rr) continue;
    const double w = 1.0 / (rr->sigma_m * rr->sigma_m);
    sum_w += w;
    sum_wr += w * rr->range_m;
  }
  // Distance between the two patterns: small-small is known; for large-small either small
  // may be the one seen, so the mean of the two large-small distances is used (equal for the
  // default equilateral layout).
  double d_m = 0.0;
  const Eigen::Vector2d s0 = patternAt(target, idx.small[0]).centre_m;
  const Eigen::Vector2d s1 = patternAt(target, idx.small[1]).centre_m;
  if (a.role == LandmarkRole::kSmall && b.role == LandmarkRole::kSmall) {
    d_m = (s0 - s1).norm();
  } else {
    const Eigen::Vector2d lc = patternAt(target, idx.large).centre_m;
    d_m = 0.5 * ((lc - s0).norm() + (lc - s1).norm());
  }
  const double theta_rad = angleBetween(*ba, *bb);
  if (theta_rad > 0.0 && d_m > 0.0) {
    const double range_m = d_m / (2.0 * std::tan(0.5 * theta_rad));
    const double sigma_m = kSeparationRelativeSigma * range_m;
    const double w = 1.0 / (sigma_m * sigma_m);
    sum_w += w;
    sum_wr += w * range_m;
  }
  if (!(sum_w > 0.0)) return false;
  out.landmark_case = 2;
  out.bearing_cam = (*ba + *bb).normalized();
  out.range_m = sum_wr / sum_w;
  out.range_sigma_m = 1.0 / std::sqrt(sum_w);
  return true;
}

// Case 3. Returns false when a bearing fails or no candidate survives.
bool threeLandmarks(const CameraModel& camera, const TargetGeometry& target,
                    const TargetIndices& idx, const std::array<const Landmark*, 3>& lm,
                    const PoseOptions& options, PoseEstimate& out) {
  std::array<Eigen::Vector3d, 3> bearings;
  for (std::size_t i = 0; i < 3; ++i) {
    const auto b = camera.unproject({lm[i]->x, lm[i]->y});
    if (!b) return false;
    bearings[i] = *b;
  }
  int n = 0;
  for (int swap = 0; swap < 2; ++swap) {
    const std::array<int, 3> pattern_idx{idx.large, idx.small[static_cast<std::size_t>(swap)],
                                         idx.small[static_cast<std::size_t>(1 - swap)]};
    std::array<Eigen::Vector3d, 3> points_target;
    for (std::size_t i = 0; i < 3; ++i)
      points_target[i] = centreOf(patternAt(target, pattern_idx[i]));
    std::array<P3PSolution, 4> sols;
    const int num = solveP3P(bearings, points_target, sols);
    for (int s = 0; s < num; ++s) {
      Eigen::Matrix3d R = sols[static_cast<std::size_t>(s)].R_cam_world;
      Eigen::Vector3d t = sols[static_cast<std::size_t>(s)].t_cam_world;
      RefinementResult refined;
      if (options.refine) {
        std::array<PatternObservation, 3> obs;
        for (std::size_t i = 0; i < 3; ++i) {
          obs[i].centre_target = points_target[i];
          obs[i].radius_m = patternAt(target, pattern_idx[i]).radius_m;
          obs[i].landmark = *lm[i];
        }
        refined = refinePose(camera, obs, R, t, options.noise);
      }
      // The printed face must look at the camera: the target's +z (into the sheet) points away.
      if (!(R.col(2).dot(t) > 0.0)) continue;
      addCandidate(camera, target, pattern_idx, lm, R, t, refined, out, n);
    }
  }
  if (n == 0) return false;
  sortCandidates(out, n);
  out.landmark_case = 3;
  const PoseCandidate& best = out.candidates[0];
  out.range_m = best.t_cam_target.norm();
  out.bearing_cam = best.t_cam_target / out.range_m;
  const Eigen::Vector3d large_cam =
      best.q_cam_target * centreOf(patternAt(target, idx.large)) + best.t_cam_target;
  const double r_large_px =
      lm[0]->radius_px > 0.0F
          ? double{lm[0]->radius_px}
          : camera.intrinsics().fx * patternAt(target, idx.large).radius_m / large_cam.z();
  out.range_sigma_m = out.range_m * (kRadiusNoisePx / r_large_px + kPoseRelativeFloor);
  return true;
}

// The strongest landmark of a role (nullptr if none), skipping `skip`.
const Landmark* strongest(const LandmarkList& lm, LandmarkRole role, const Landmark* skip) {
  const Landmark* best = nullptr;
  for (const Landmark& l : lm) {
    if (l.role != role || &l == skip) continue;
    if (best == nullptr || l.score > best->score) best = &l;
  }
  return best;
}

}  // namespace

Status estimatePose(const CameraModel& camera, const TargetGeometry& target,
                    const LandmarkList& landmarks, PoseEstimate& out, const PoseOptions& options) {
  out = PoseEstimate{};
  if (landmarks.count <= 0) return Status::okStatus();
  const TargetIndices idx = findPatterns(target);
  if (idx.large < 0) return Error{"estimatePose: target has no large pattern"};

  const Landmark* large = strongest(landmarks, LandmarkRole::kLarge, nullptr);
  const Landmark* small0 = strongest(landmarks, LandmarkRole::kSmall, nullptr);
  const Landmark* small1 = strongest(landmarks, LandmarkRole::kSmall, small0);
  const bool has_two_small_patterns = idx.num_small == 2;

  if (large != nullptr && small0 != nullptr && small1 != nullptr && has_two_small_patterns) {
    if (threeLandmarks(camera, target, idx, {large, small0, small1}, options, out)) {
      return Status::okStatus();
    }
    out = PoseEstimate{};
    return singleLandmark(camera, target, idx, *large, out);
  }
  if (small0 != nullptr && (large != nullptr || small1 != nullptr)) {
    if (!has_two_small_patterns) return Error{"estimatePose: target lacks two small patterns"};
    const Landmark* other = large != nullptr ? large : small1;
    if (other != nullptr && twoLandmarks(camera, target, idx, *other, *small0, out)) {
      twoLandmarkPoses(camera, target, idx, *other, *small0, options, out);
      return Status::okStatus();
    }
    out = PoseEstimate{};
  }
  if (small0 != nullptr && idx.num_small == 0) {
    return Error{"estimatePose: target has no small pattern"};
  }
  // One landmark: the strongest with a known role, else the strongest of all.
  const Landmark* pick = nullptr;
  for (const Landmark& l : landmarks) {
    if (l.role == LandmarkRole::kUnknown) continue;
    if (pick == nullptr || l.score > pick->score) pick = &l;
  }
  if (pick == nullptr) {
    for (const Landmark& l : landmarks) {
      if (pick == nullptr || l.score > pick->score) pick = &l;
    }
  }
  if (pick == nullptr) return Error{"estimatePose: no landmark"};  // unreachable: count > 0
  return singleLandmark(camera, target, idx, *pick, out);
}

}  // namespace ssl::geometry
