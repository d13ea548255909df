// assignRoles on landmark sets built from the projected target: orders, extras, partial views.
#include "detect/role_assigner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "render/target_renderer.hpp"
#include "render_cases.hpp"

namespace ssl::detect {
namespace {

using testing::kDeg;

Landmark landmarkOf(const testing::Truth& t) {
  Landmark l;
  l.x = static_cast<float>(t.u);
  l.y = static_cast<float>(t.v);
  l.radius_px = static_cast<float>(t.radius_px);
  l.score = 0.9F;
  l.profile_fit = 0.9F;
  l.role = LandmarkRole::kLarge;  // garbage the assigner must overwrite
  return l;
}

struct Labelled {
  Landmark lm;
  LandmarkRole expected;
};

// Fills `list` from `items` and checks every role after assignRoles.
void expectRoles(const TargetGeometry& target, const std::vector<Labelled>& items) {
  LandmarkList list;
  for (const Labelled& it : items) ASSERT_TRUE(list.push(it.lm));
  assignRoles(target, list);
  ASSERT_EQ(list.count, static_cast<int>(items.size()));
  for (int i = 0; i < list.count; ++i) {
    const Labelled& it = items[static_cast<std::size_t>(i)];
    // The assigner changes roles only, never positions or radii.
    EXPECT_EQ(list[i].x, it.lm.x);
    EXPECT_EQ(list[i].radius_px, it.lm.radius_px);
    EXPECT_EQ(list[i].role, it.expected)
        << "landmark " << i << " at (" << it.lm.x << ", " << it.lm.y << ") r " << it.lm.radius_px
        << ": got " << toString(list[i].role) << ", want " << toString(it.expected);
  }
}

std::vector<Eigen::Isometry3d> poses() {
  return {render::poseFacingCamera(1.5),
          render::poseFacingCamera(1.0, 30.0 * kDeg, 0.0, 0.1, -0.05),
          render::poseFacingCamera(2.5, -100.0 * kDeg, 35.0 * kDeg),
          render::poseFacingCamera(0.8, 170.0 * kDeg, -40.0 * kDeg, -0.1, 0.1),
          render::poseFacingCamera(4.0, 0.0, 50.0 * kDeg)};
}

std::vector<Labelled> truthLandmarks(const TargetGeometry& target, const Eigen::Isometry3d& pose) {
  std::vector<Labelled> v;
  for (const testing::Truth& t :
       testing::projectPatterns(target, render::PinholeIntrinsics{}, pose))
    v.push_back({landmarkOf(t), testing::expectedRole(t.role)});
  return v;
}

class RoleAssigner : public ::testing::Test {
 protected:
  TargetGeometry target_ = TargetGeometry::defaultA3();
  std::mt19937 rng_{7};
};

TEST_F(RoleAssigner, FullTargetGetsLargeSmallSmallInAnyOrder) {
  for (const Eigen::Isometry3d& pose : poses()) {
    std::vector<Labelled> items = truthLandmarks(target_, pose);
    ASSERT_EQ(items.size(), 3U);
    ASSERT_EQ(items[0].expected, LandmarkRole::kLarge);
    expectRoles(target_, items);
    for (int k = 0; k < 6; ++k) {
      std::shuffle(items.begin(), items.end(), rng_);
      expectRoles(target_, items);
    }
  }
}

TEST_F(RoleAssigner, WorksForTheLongRangeTarget) {
  const TargetGeometry a1 = TargetGeometry::longRangeA1();
  expectRoles(a1, truthLandmarks(a1, render::poseFacingCamera(3.0, 0.4)));
}

TEST_F(RoleAssigner, ExtraFalseLandmarkFarAwayStaysUnknown) {
  std::uniform_real_distribution<float> radius(3.0F, 60.0F);
  std::uniform_real_distribution<float> angle(0.0F, 6.2831853F);
  for (const Eigen::Isometry3d& pose : poses()) {
    for (int k = 0; k < 8; ++k) {
      std::vector<Labelled> items = truthLandmarks(target_, pose);
      const Landmark large = items[0].lm;
      // Far: 12 large radii (or at least 300 px) from the large pattern, in a random direction.
      const float dist = std::max(300.0F, 12.0F * large.radius_px);
      const float a = angle(rng_);
      Landmark extra;
      extra.x = large.x + dist * std::cos(a);
      extra.y = large.y + dist * std::sin(a);
      extra.radius_px = radius(rng_);
      items.push_back({extra, LandmarkRole::kUnknown});
      std::shuffle(items.begin(), items.end(), rng_);
      expectRoles(target_, items);
    }
  }
}

TEST_F(RoleAssigner, LargeAndOneSmallAreLargeAndSmall) {
  for (const Eigen::Isometry3d& pose : poses()) {
    const std::vector<Labelled> all = truthLandmarks(target_, pose);
    for (const std::size_t small : {1U, 2U}) {
      expectRoles(target_, {all[0], all[small]});
      expectRoles(target_, {all[small], all[0]});
    }
  }
}

TEST_F(RoleAssigner, TwoSmallOnlyAreBothSmall) {
  for (const Eigen::Isometry3d& pose : poses()) {
    const std::vector<Labelled> all = truthLandmarks(target_, pose);
    expectRoles(target_, {all[1], all[2]});
    expectRoles(target_, {all[2], all[1]});
  }
}

TEST_F(RoleAssigner, ALoneLandmarkIsUnknown) {
  for (const Eigen::Isometry3d& pose : poses()) {
    const std::vector<Labelled> all = truthLandmarks(target_, pose);
    for (const Labelled& one : all) expectRoles(target_, {{one.lm, LandmarkRole::kUnknown}});
  }
  // And an empty list is fine.
  LandmarkList none;
  assignRoles(target_, none);
  EXPECT_EQ(none.count, 0);
}

TEST_F(RoleAssigner, EqualRadiiAtTheWrongSpacingAreAllUnknown) {
  // Radius 20 px; the target's small-small spacing would be 3.6 radii (72 px): these are
  // 200 px apart, on a triangle.
  std::vector<Labelled> items;
  for (int i = 0; i < 3; ++i) {
    Landmark l;
    const double a = i * 2.0943951;
    l.x = static_cast<float>(320.0 + 115.47 * std::cos(a));
    l.y = static_cast<float>(240.0 + 115.47 * std::sin(a));
    l.radius_px = 20.0F;
    l.role = LandmarkRole::kSmall;
    items.push_back({l, LandmarkRole::kUnknown});
  }
  expectRoles(target_, items);
  // A landmark without a radius cannot be placed either.
  std::vector<Labelled> no_radius = truthLandmarks(target_, render::poseFacingCamera(1.5));
  for (Labelled& it : no_radius) {
    it.lm.radius_px = 0.0F;
    it.expected = LandmarkRole::kUnknown;
  }
  expectRoles(target_, no_radius);
}

}  // namespace
}  // namespace ssl::detect
