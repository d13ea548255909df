// Tests of the target's placement, schedule (remove, replace, move) and sway.
#include "sim/target_track.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ssl::sim {
namespace {

constexpr double kPi = std::numbers::pi;

TargetPlacement still(const Eigen::Vector3d& position, double heading_rad = 0.0) {
  TargetPlacement p;
  p.pose.position_world_m = position;
  p.pose.heading_rad = heading_rad;
  return p;
}

TEST(PlanarPose, HeadingZeroFacesAVehicleHeadingNorth) {
  PlanarPose pose;
  const Eigen::Isometry3d T = pose.toIsometry();
  // Target x (right on the sheet) -> east, y (down on the sheet) -> down, z (into) -> north.
  EXPECT_TRUE(T.linear().col(0).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(T.linear().col(1).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(T.linear().col(2).isApprox(Eigen::Vector3d::UnitX()));
  // Heading 90 degrees: the sheet's normal points east; roll turns it about that normal.
  pose.heading_rad = kPi / 2.0;
  pose.roll_rad = 0.2;
  const Eigen::Isometry3d U = pose.toIsometry();
  EXPECT_TRUE(U.linear().col(2).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_NEAR(U.linear().col(1).z(), std::cos(0.2), 1e-12);
}

TEST(TargetTrack, StillTargetStaysAtItsPlacement) {
  const TargetTrack track(still({10.0, 0.0, 1.5}), 1);
  for (double t : {0.0, 3.0, 100.0}) {
    const TargetTrack::State s = track.at(t);
    EXPECT_TRUE(s.present);
    EXPECT_TRUE(s.T_world_target.translation().isApprox(Eigen::Vector3d(10.0, 0.0, 1.5)));
    EXPECT_TRUE(s.T_world_target.isApprox(s.T_world_nominal));
  }
}

// The paper's experiments A and B: removed, replaced, then moved left, right and back.
TEST(TargetTrack, ScheduleRemovesReplacesAndMoves) {
  TargetPlacement p = still({10.0, 0.0, 1.0});
  const auto event = [](double t, TargetEventKind k, double dx = 0.0, double dur = 0.0) {
    TargetEvent e;
    e.t_s = t;
    e.kind = k;
    e.by_m = Eigen::Vector3d(dx, 0.0, 0.0);
    e.duration_s = dur;
    return e;
  };
  p.schedule = {event(140, TargetEventKind::kRemove), event(225, TargetEventKind::kReplace),
                event(300, TargetEventKind::kMove, -0.5, 2.0),
                event(330, TargetEventKind::kMove, 1.0, 2.0),
                event(360, TargetEventKind::kMove, -0.5, 2.0)};
  ASSERT_FALSE(validatePlacement(p).has_value());
  const TargetTrack track(p, 1);
  EXPECT_TRUE(track.at(139.9).present);
  EXPECT_FALSE(track.at(140.0).present);
  EXPECT_FALSE(track.at(224.0).present);
  EXPECT_TRUE(track.at(225.0).present);
  const auto east = [&](double t) { return track.at(t).T_world_target.translation().y(); };
  // "Left" as the vehicle facing the target (heading north) sees it: west (-y).
  EXPECT_NEAR(east(299.0), 0.0, 1e-12);
  EXPECT_NEAR(east(301.0), -0.25, 1e-12);  // half way through the smoothstep
  EXPECT_NEAR(east(305.0), -0.5, 1e-12);
  EXPECT_NEAR(east(335.0), 0.5, 1e-12);
  EXPECT_NEAR(east(365.0), 0.0, 1e-12);
  // The motion is continuous (no jump larger than a smooth 2 s move allows in 10 ms).
  double worst = 0.0;
  for (double t = 299.0; t < 303.0; t += 0.01)
    worst = std::max(worst, std::abs(east(t + 0.01) - east(t)));
  EXPECT_LT(worst, 0.5 * 1.5 / 2.0 * 0.01 + 1e-9);  // peak smoothstep speed 1.5 x mean
  // Depth and range unchanged.
  EXPECT_NEAR(track.at(305.0).T_world_target.translation().x(), 10.0, 1e-12);
}

TEST(TargetTrack, MoveToAPose) {
  TargetPlacement p = still({10.0, 0.0, 1.0});
  TargetEvent e;
  e.t_s = 5.0;
  e.kind = TargetEventKind::kMove;
  PlanarPose to;
  to.position_world_m = Eigen::Vector3d(8.0, 2.0, 2.0);
  to.heading_rad = 0.5;
  e.move_to = true;
  e.to = to;
  p.schedule = {e};
  const TargetTrack track(p, 1);
  EXPECT_TRUE(track.at(5.0).T_world_target.isApprox(to.toIsometry()));
}

TEST(TargetTrack, RefusesUnorderedOrOverlappingEvents) {
  TargetPlacement p = still({10.0, 0.0, 1.0});
  TargetEvent a;
  a.t_s = 10.0;
  a.kind = TargetEventKind::kMove;
  a.duration_s = 5.0;
  TargetEvent b = a;
  b.t_s = 12.0;
  p.schedule = {a, b};
  EXPECT_EQ(validatePlacement(p).value_or(""),
            "schedule[1].t_s: starts before the previous move ends");
  b.t_s = 5.0;
  p.schedule = {a, b};
  EXPECT_EQ(validatePlacement(p).value_or(""),
            "schedule[1].t_s: events must be in time order (5 after 10)");
}

TEST(TargetTrack, SwaysWithTheConfiguredAmplitudeDeterministically) {
  TargetPlacement p = still({10.0, 0.0, 1.0});
  p.sway.translation_m = 0.03;
  p.sway.rotation_rad = 0.05;
  p.sway.period_s = 4.0;
  const TargetTrack track(p, 42);
  double sum_sq_x = 0.0;
  double sum_sq_angle = 0.0;
  double max_offset = 0.0;
  const int n = 60000;
  for (int i = 0; i < n; ++i) {  // 600 s
    const TargetTrack::State s = track.at(i * 0.01);
    const Eigen::Isometry3d d = s.T_world_nominal.inverse() * s.T_world_target;
    sum_sq_x += d.translation().x() * d.translation().x();
    const Eigen::AngleAxisd aa(d.linear());
    sum_sq_angle += aa.angle() * aa.angle();
    max_offset = std::max(max_offset, d.translation().norm());
  }
  // RMS per axis as configured (the periods are random: allow 15%); the rotation's RMS
  // angle is over three axes.
  EXPECT_NEAR(std::sqrt(sum_sq_x / n), 0.03, 0.0045);
  EXPECT_NEAR(std::sqrt(sum_sq_angle / n), 0.05 * std::sqrt(3.0), 0.15 * 0.05 * std::sqrt(3.0));
  EXPECT_LT(max_offset, 2.0 * 0.03 * std::sqrt(2.25) + 1e-9);  // 2 waves of 0.03 on x, y; half on z
  // Same seed, same sway; another seed, another one.
  const TargetTrack again(p, 42);
  const TargetTrack other(p, 43);
  EXPECT_TRUE(again.at(12.3).T_world_target.isApprox(track.at(12.3).T_world_target, 0.0));
  EXPECT_FALSE(other.at(12.3).T_world_target.isApprox(track.at(12.3).T_world_target, 1e-6));
}

}  // namespace
}  // namespace ssl::sim
