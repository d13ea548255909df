// TargetTrack: the target's nominal pose through its schedule, times its sway.
#include "sim/target_track.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "sim/random.hpp"

namespace ssl::sim {
namespace {

// Object axes in a heading-0 vehicle-like frame (x north, y east, z down): object x -> east,
// object y -> down, object z -> north.
Eigen::Matrix3d objectAxes() {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitY();
  R.col(1) = Eigen::Vector3d::UnitZ();
  R.col(2) = Eigen::Vector3d::UnitX();
  return R;
}

double smoothstep(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * (3.0 - 2.0 * x);
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond qa(a.linear());
  const Eigen::Quaterniond qb(b.linear());
  T.linear() = qa.slerp(s, qb).toRotationMatrix();
  T.translation() = (1.0 - s) * a.translation() + s * b.translation();
  return T;
}

bool finitePose(const PlanarPose& p) {
  return p.position_world_m.allFinite() && std::isfinite(p.heading_rad) &&
         std::isfinite(p.pitch_rad) && std::isfinite(p.roll_rad);
}

}  // namespace

Eigen::Isometry3d PlanarPose::toIsometry() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Yaw-pitch-roll of a virtual vehicle facing the printed face, then the object's axes;
  // roll is about the vehicle's x axis, which is the object's z axis.
  T.linear() = (Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix() *
               objectAxes();
  T.translation() = position_world_m;
  return T;
}

std::optional<std::string> validatePlacement(const TargetPlacement& p) {
  if (!finitePose(p.pose)) return "pose: must be finite";
  const SwayParams& s = p.sway;
  if (!(s.translation_m >= 0.0) || !std::isfinite(s.translation_m)) {
    return "sway.translation_m: must be >= 0";
  }
  if (!(s.rotation_rad >= 0.0) || !std::isfinite(s.rotation_rad)) {
    return "sway.rotation_rad: must be >= 0";
  }
  if (!(s.period_s > 0.0) || !std::isfinite(s.period_s)) return "sway.period_s: must be > 0";
  for (std::size_t i = 0; i < p.schedule.size(); ++i) {
    const TargetEvent& e = p.schedule[i];
    const std::string f = "schedule[" + std::to_string(i) + "]";
    if (!(e.t_s >= 0.0) || !std::isfinite(e.t_s)) return f + ".t_s: must be >= 0";
    if (i > 0 && e.t_s < p.schedule[i - 1].t_s) {
      std::ostringstream m;
      m << f << ".t_s: events must be in time order (" << e.t_s << " after "
        << p.schedule[i - 1].t_s << ")";
      return m.str();
    }
    if (!(e.duration_s >= 0.0) || !std::isfinite(e.duration_s)) {
      return f + ".duration_s: must be >= 0";
    }
    if (!e.by_m.allFinite()) return f + ".by_m: must be finite";
    // A move starting while the previous one runs would jump: the track keeps one motion.
    if (i > 0 && p.schedule[i - 1].kind == TargetEventKind::kMove &&
        e.t_s < p.schedule[i - 1].t_s + p.schedule[i - 1].duration_s) {
      return f + ".t_s: starts before the previous move ends";
    }
    if (e.move_to && !finitePose(e.to)) return f + ".to: must be finite";
  }
  return std::nullopt;
}

TargetTrack::TargetTrack(const TargetPlacement& placement, std::uint64_t seed)
    : placement_(placement), start_(placement.pose.toIsometry()) {
  Eigen::Isometry3d pose = start_;
  bool present = placement.present_at_start;
  segments_.reserve(placement.schedule.size());
  for (const TargetEvent& e : placement.schedule) {
    Segment s;
    s.t_s = e.t_s;
    s.from = pose;
    switch (e.kind) {
      case TargetEventKind::kRemove:
        present = false;
        break;
      case TargetEventKind::kReplace:
        present = true;
        break;
      case TargetEventKind::kMove:
        pose = e.move_to ? e.to.toIsometry() : pose * Eigen::Translation3d(e.by_m);
        s.duration_s = e.duration_s;
        break;
    }
    s.to = pose;
    s.present = present;
    segments_.push_back(s);
  }

  Rng rng(seed);
  for (std::size_t k = 0; k < sway_.size(); ++k) {
    double rms = k < 3 ? placement.sway.translation_m : placement.sway.rotation_rad;
    if (k == 2) rms *= 0.5;
    for (Wave& w : sway_[k]) {
      w.amplitude = rms;  // two sinusoids of amplitude A: the sum's RMS is A
      w.omega_rad_s =
          2.0 * std::numbers::pi / (placement.sway.period_s * (0.5 + 1.5 * rng.uniform()));
      w.phase_rad = 2.0 * std::numbers::pi * rng.uniform();
    }
  }
}

Eigen::Isometry3d TargetTrack::sway(double t_s) const {
  Eigen::Matrix<double, 6, 1> x;
  for (std::size_t k = 0; k < sway_.size(); ++k) {
    double v = 0.0;
    for (const Wave& w : sway_[k]) v += w.amplitude * std::sin(w.omega_rad_s * t_s + w.phase_rad);
    x[static_cast<Eigen::Index>(k)] = v;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d rot = x.tail<3>();
  const double angle = rot.norm();
  if (angle > 0.0) T.linear() = Eigen::AngleAxisd(angle, rot / angle).toRotationMatrix();
  T.translation() = x.head<3>();
  return T;
}

TargetTrack::State TargetTrack::at(double t_s) const {
  State st;
  st.present = placement_.present_at_start;
  st.T_world_nominal = start_;
  for (const Segment& s : segments_) {
    if (t_s < s.t_s) break;
    st.present = s.present;
    const double progress = s.duration_s > 0.0 ? (t_s - s.t_s) / s.duration_s : 1.0;
    st.T_world_nominal = progress >= 1.0 ? s.to : interpolate(s.from, s.to, smoothstep(progress));
  }
  st.T_world_target = st.T_world_nominal * sway(t_s);
  return st;
}

}  // namespace ssl::sim
