// Detector::detect allocates nothing: global operator new is replaced by a counting one.
//
// This file replaces every global operator new / delete, so it is its own test executable.
// The replacements count calls while `g_counting` is set and forward to malloc / free (which
// ASan intercepts, so the test also runs under AddressSanitizer).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>
#include <vector>

#include "detect/detector.hpp"
#include "render/target_renderer.hpp"
#include "render_cases.hpp"

// The counting global operator new / delete (this file is its own test executable).
#include "alloc_counter.hpp"

namespace ssl::detect {
namespace {

// The hook itself works: without it, a zero count would prove nothing.
TEST(DetectorAlloc, CountingHookSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  {
    auto a = std::make_unique<int>(3);
    std::vector<double> v(100);
    auto* b = new (std::nothrow) float[7];
    delete[] b;
    struct alignas(128) Wide {
      float f[32];
    };
    auto w = std::make_unique<Wide>();
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(w.get()) % 128, 0U);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 4);
}

TEST(DetectorAlloc, DetectAllocatesNothing) {
  const TargetGeometry target = TargetGeometry::defaultA3();
  const render::PinholeIntrinsics cam{};
  const Eigen::Isometry3d pose = render::poseFacingCamera(1.2, 15.0 * testing::kDeg, 0.3);
  const Image<std::uint8_t> img = render::renderTarget(target, cam, pose);
  const auto truth = testing::projectPatterns(target, cam, pose);
  std::vector<Rect> rois;
  for (const testing::Truth& t : truth) {
    rois.push_back(Rect{static_cast<int>(t.u) - 50, static_cast<int>(t.v) - 50, 100, 100});
  }
  rois.push_back(Rect{-30, 400, 100, 100});  // partly outside the frame

  auto created = Detector::create(DetectorConfig{}, target, cam.width, cam.height);
  ASSERT_TRUE(created) << created.error().message;
  auto det = std::make_unique<Detector>(std::move(*created));
  DetectorConfig paper_config;
  paper_config.paper_mode = true;
  auto created_paper = Detector::create(paper_config, target, cam.width, cam.height);
  ASSERT_TRUE(created_paper) << created_paper.error().message;
  auto paper = std::make_unique<Detector>(std::move(*created_paper));
  auto lm = std::make_unique<LandmarkList>();
  // A smaller frame (a view into the render) exercises the size checks too.
  const ImageView<const std::uint8_t> part = img.view().sub(0, 0, 400, 300);

  bool all_ok = true;
  int found = 0;
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 5; ++i) {
    all_ok = all_ok && det->detect(img.view(), {}, *lm).ok();
    found += lm->count;
    all_ok = all_ok && det->detect(img.view(), rois, *lm).ok();
    found += lm->count;
    all_ok = all_ok && det->detect(part, {}, *lm).ok();
    all_ok = all_ok && paper->detect(img.view(), rois, *lm).ok();
  }
  g_counting = false;
  const long allocations = g_allocations.load();

  EXPECT_TRUE(all_ok);
  EXPECT_EQ(found, 5 * 6);  // three landmarks per call, full frame and ROIs
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace ssl::detect
