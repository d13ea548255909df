// ThrusterAllocator: exact for feasible demands, weights, priorities under saturation, checks.
#include "control/thruster_allocator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "vehicle_fixture.hpp"

namespace ssl::control {
namespace {

using test::vectoredSix;

Wrench wrench(double x, double y, double z, double k, double m, double n) {
  Wrench w;
  w << x, y, z, k, m, n;
  return w;
}

ThrusterAllocator make(const AllocationConfig& c) {
  auto a = ThrusterAllocator::create(c);
  EXPECT_TRUE(a.ok()) << (a.ok() ? "" : a.error().message);
  return *a;
}

TEST(ThrusterAllocator, VectoredSixControlsEverythingButPitch) {
  const ThrusterAllocator a = make(vectoredSix());
  EXPECT_EQ(a.rank(), 5);
  for (const int axis : {kSurge, kSway, kHeave, kRoll, kYaw}) EXPECT_TRUE(a.controllable(axis));
  EXPECT_FALSE(a.controllable(kPitch));
  // The pseudo-inverse is a right inverse on the controllable axes, and unused rows are 0.
  const auto& b = a.config().matrix;
  const Eigen::Matrix<double, 6, 6> bp = b * a.pseudoInverse();
  for (const int axis : {kSurge, kSway, kHeave, kRoll, kYaw}) {
    EXPECT_NEAR(bp(axis, axis), 1.0, 1e-12);
  }
  EXPECT_TRUE(a.pseudoInverse().bottomRows(2).isZero(0.0));
}

// Demands produced by commands of norm <= 0.3 * sqrt(6) < 1 have a minimum-norm allocation
// within bounds: they must come out exactly, unsaturated.
TEST(ThrusterAllocator, FeasibleDemandsAreMetExactly) {
  const ThrusterAllocator a = make(vectoredSix());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int trial = 0; trial < 500; ++trial) {
    ThrusterCommands cmd = ThrusterCommands::Zero();
    for (int i = 0; i < 6; ++i) cmd[i] = u(rng);
    const Wrench demand = a.config().matrix * cmd;
    const Allocation out = a.allocate(demand);
    ASSERT_FALSE(out.saturated) << trial;
    ASSERT_LT((out.achieved - demand).norm(), 1e-9) << trial;
    ASSERT_LE(out.commands.cwiseAbs().maxCoeff(), 1.0);
    // Minimum norm: never more effort than the commands that made the demand.
    ASSERT_LE(out.commands.norm(), cmd.norm() + 1e-12);
  }
}

// A larger weight makes a thruster do less of the same (exact) job. (The four horizontal
// thrusters must also cancel sway and yaw, so the null space left to shift work in is one
// direction, (1, 1, -1, -1): thruster 0 drops from 0.283 to 0.162.)
TEST(ThrusterAllocator, WeightsShiftTheWorkAwayFromCostlyThrusters) {
  AllocationConfig c = vectoredSix();
  const Wrench demand = wrench(20, 0, 0, 0, 0, 0);
  const Allocation even = make(c).allocate(demand);
  c.weights[0] = 4.0;
  const Allocation uneven = make(c).allocate(demand);
  EXPECT_LT((uneven.achieved - demand).norm(), 1e-9);
  EXPECT_LT(std::abs(uneven.commands[0]), 0.6 * std::abs(even.commands[0]));
  EXPECT_GT(std::abs(uneven.commands[2]), std::abs(even.commands[2]));  // the rear pair takes over
}

// Surge far beyond what the thrusters give, with a yaw demand: yaw comes out exactly (its
// level is allocated first), surge gets all the authority that is left.
TEST(ThrusterAllocator, SaturationKeepsYawAndScalesSurge) {
  const ThrusterAllocator a = make(vectoredSix());
  const Wrench demand = wrench(200, 0, 0, 0, 0, 10);
  const Allocation out = a.allocate(demand);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.achieved[kYaw], 10.0, 1e-9);
  EXPECT_GT(out.achieved[kSurge], 0.0);
  EXPECT_LT(out.achieved[kSurge], 200.0);
  EXPECT_NEAR(out.achieved[kSway], 0.0, 1e-9);  // surge is scaled, not bent into sway
  EXPECT_LE(out.commands.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_NEAR(out.commands.cwiseAbs().maxCoeff(), 1.0, 1e-12);  // all the headroom is used
  // Max surge with 10 N m of yaw on the four horizontal thrusters: each gives
  // 25 * sqrt(0.5) N of surge per unit; yaw takes 10 / (4 * 25 * 0.3536) = 0.283 of the
  // command on each, leaving 0.717: surge = 4 * 0.717 * 17.68 N = 50.7 N.
  EXPECT_NEAR(out.achieved[kSurge], 4.0 * (1.0 - 10.0 / (4 * 25 * 0.35355339)) * 17.6776695, 1e-3);
  EXPECT_EQ(out.level_scale[0], 1.0);  // the yaw level
  EXPECT_LT(out.level_scale[2], 1.0);  // surge and sway
}

// A proportional allocation (scale everything) would cut yaw too: show the difference.
TEST(ThrusterAllocator, PlainScalingWouldHaveCutYaw) {
  const ThrusterAllocator a = make(vectoredSix());
  const Wrench demand = wrench(200, 0, 0, 0, 0, 10);
  const ThrusterCommands raw = a.pseudoInverse() * demand;
  const ThrusterCommands scaled = raw / raw.cwiseAbs().maxCoeff();
  const Wrench plain = a.config().matrix * scaled;
  EXPECT_LT(plain[kYaw], 5.0);  // yaw shrunk with surge
  EXPECT_NEAR(a.allocate(demand).achieved[kYaw], 10.0, 1e-9);
}

// Yaw alone beyond the thrusters (max 35.4 N m): scaled, direction kept, nothing left for surge.
TEST(ThrusterAllocator, YawAloneSaturatingIsScaledAndLowerLevelsGetNothing) {
  const ThrusterAllocator a = make(vectoredSix());
  const Allocation out = a.allocate(wrench(30, 0, 0, 0, 0, -100));
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.achieved[kYaw], -4 * 25 * 0.35355339, 1e-6);
  EXPECT_NEAR(out.achieved[kSurge], 0.0, 1e-9);
  EXPECT_EQ(out.level_scale[2], 0.0);
}

// Roll (priority 0) and heave (priority 1) share the two vertical thrusters: under
// saturation roll is kept and heave scaled; surge on other thrusters is unaffected.
TEST(ThrusterAllocator, PriorityLevelsAreAllocatedInOrder) {
  const ThrusterAllocator a = make(vectoredSix());
  const Allocation out = a.allocate(wrench(20, 0, 80, 2, 0, 0));
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(out.achieved[kRoll], 2.0, 1e-9);
  EXPECT_LT(out.achieved[kHeave], 50.0);
  EXPECT_GT(out.achieved[kHeave], 30.0);
  EXPECT_NEAR(out.achieved[kSurge], 20.0, 1e-9);
}

TEST(ThrusterAllocator, ANonFiniteDemandGivesZeroCommands) {
  const ThrusterAllocator a = make(vectoredSix());
  const Allocation out = a.allocate(wrench(NAN, 0, 0, 0, 0, 1));
  EXPECT_TRUE(out.commands.isZero(0.0));
  EXPECT_TRUE(out.saturated);
}

TEST(ThrusterAllocator, CreateNamesTheBadField) {
  AllocationConfig c = vectoredSix();
  c.thruster_count = 0;
  EXPECT_EQ(ThrusterAllocator::create(c).error().message,
            "allocation.thruster_count: must be in 1..8, got 0");
  c.thruster_count = 9;
  EXPECT_FALSE(ThrusterAllocator::create(c).ok());
  c = vectoredSix();
  c.matrix(2, 1) = INFINITY;
  EXPECT_EQ(ThrusterAllocator::create(c).error().message,
            "allocation.matrix[2][1]: must be finite, got inf");
  c = vectoredSix();
  c.matrix.col(3).setZero();
  EXPECT_EQ(ThrusterAllocator::create(c).error().message,
            "allocation.matrix: column 3 (thruster 3) is all zero");
  c = vectoredSix();
  c.weights[4] = 0.0;
  EXPECT_EQ(ThrusterAllocator::create(c).error().message,
            "allocation.weights[4]: must be finite and > 0, got 0");
  c = vectoredSix();
  c.axis_priority[kYaw] = 6;
  EXPECT_EQ(ThrusterAllocator::create(c).error().message,
            "allocation.axis_priority.yaw: must be in 0..5, got 6");
}

}  // namespace
}  // namespace ssl::control
