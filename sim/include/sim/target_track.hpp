// TargetTrack: where the target is at any time: its placement, its schedule, its sway.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ssl::sim {

// A pose of a planar object in the world (NED). The object frame is the target frame of
// core/target/target.hpp (x right and y down on the printed sheet, z into the sheet). At
// heading 0, pitch 0, roll 0 its z axis points north and its y axis down, so a vehicle with
// the same heading, in front of it, sees the printed face upright. Heading turns about down
// (NED z), then pitch about the rotated east axis, then roll about the rotated z axis of
// the object (yaw-pitch-roll, as for a vehicle).
struct PlanarPose {
  Eigen::Vector3d position_world_m = Eigen::Vector3d::Zero();  // object origin, NED
  double heading_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;

  [[nodiscard]] Eigen::Isometry3d toIsometry() const;  // T_world_object
};

// The target swaying on its mooring: each of the 3 translations and 3 rotations (in the
// target's own frame) is a sum of 2 sinusoids with periods in [0.5, 2] x period_s and
// phases drawn from the seed, RMS amplitude as given.
struct SwayParams {
  double translation_m = 0.0;  // RMS per axis (z, along the normal, gets half)
  double rotation_rad = 0.0;   // RMS per axis
  double period_s = 5.0;
};

enum class TargetEventKind {
  kRemove,   // taken out of the water: not rendered, no contact
  kReplace,  // put back where it was
  kMove,     // moved (over duration_s) by an offset or to a pose
};

struct TargetEvent {
  double t_s = 0.0;
  TargetEventKind kind = TargetEventKind::kRemove;
  // kMove: either `by_m`, an offset in the target's frame at the time of the move (x to the
  // right as seen from in front of the printed face, y down, z away from that viewer: "0.5 m
  // to the left" is (-0.5, 0, 0)), or, when `move_to` is set, the pose `to`. The motion is a
  // smoothstep over duration_s (0: instantaneous), as a diver moving the target would do it.
  // (A flag rather than std::optional: GCC 12 warns, falsely, on copies of an optional
  // holding Eigen members under ASan.)
  Eigen::Vector3d by_m = Eigen::Vector3d::Zero();
  bool move_to = false;
  PlanarPose to;
  double duration_s = 0.0;
};

struct TargetPlacement {
  PlanarPose pose;
  SwayParams sway;
  bool present_at_start = true;
  std::vector<TargetEvent> schedule;  // ascending t_s
};

std::optional<std::string> validatePlacement(const TargetPlacement& placement);

// The target's pose and presence at time t. Precomputes the pose after every event, so
// poseAt() is a few sinusoids and a walk over the (short) schedule; allocates nothing after
// construction.
class TargetTrack {
 public:
  TargetTrack() = default;
  TargetTrack(const TargetPlacement& placement, std::uint64_t seed);

  struct State {
    bool present = false;
    Eigen::Isometry3d T_world_target = Eigen::Isometry3d::Identity();   // with sway
    Eigen::Isometry3d T_world_nominal = Eigen::Isometry3d::Identity();  // without sway
  };
  [[nodiscard]] State at(double t_s) const;
  [[nodiscard]] const TargetPlacement& placement() const { return placement_; }

 private:
  // Sway offset (rotation vector, translation) in the target frame at t.
  [[nodiscard]] Eigen::Isometry3d sway(double t_s) const;

  struct Segment {
    double t_s = 0.0;
    double duration_s = 0.0;
    bool present = true;
    Eigen::Isometry3d from = Eigen::Isometry3d::Identity();  // pose before this event
    Eigen::Isometry3d to = Eigen::Isometry3d::Identity();    // pose after it
  };
  struct Wave {
    double amplitude = 0.0;
    double omega_rad_s = 0.0;
    double phase_rad = 0.0;
  };

  TargetPlacement placement_;
  Eigen::Isometry3d start_ = Eigen::Isometry3d::Identity();
  std::vector<Segment> segments_;
  std::array<std::array<Wave, 2>, 6> sway_{};  // tx, ty, tz, rx, ry, rz
};

// Objects that are not the target, for scenario E (false targets): a single self-similar
// circle, or a ring-like texture. Held by the world, placed like the target (its frame:
// printed face towards -z) and rendered by the camera (SimCamera::setDistractors says how
// they look); no contact, no sway, never removed.
enum class DistractorKind { kSingleCircle, kRingTexture };

struct Distractor {
  DistractorKind kind = DistractorKind::kSingleCircle;
  PlanarPose pose;
  double radius_m = 0.1;
};

}  // namespace ssl::sim
