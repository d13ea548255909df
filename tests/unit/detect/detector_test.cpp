// Detector: configuration checks, full-frame and ROI detection on renders, errors, paper mode.
#include "detect/detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "render/target_renderer.hpp"
#include "render_cases.hpp"

namespace ssl::detect {
namespace {

using testing::kDeg;

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

// A 100x100 ROI centred on a projected pattern.
Rect roiAround(const testing::Truth& t, int size = 100) {
  return Rect{static_cast<int>(std::lround(t.u)) - size / 2,
              static_cast<int>(std::lround(t.v)) - size / 2, size, size};
}

class DetectorTest : public ::testing::Test {
 protected:
  // Detectors are large (the radius estimator's tables): keep them on the heap.
  std::unique_ptr<Detector> make(const DetectorConfig& config = {}, int w = 640, int h = 480) {
    auto d = Detector::create(config, target_, w, h);
    EXPECT_TRUE(d) << (d ? "" : d.error().message);
    if (!d) return nullptr;
    return std::make_unique<Detector>(std::move(*d));
  }

  // Every pattern found within tol_px with the right role.
  void expectAllThree(const LandmarkList& lm, const Eigen::Isometry3d& pose, double tol_px) {
    for (const testing::Truth& t : testing::projectPatterns(target_, cam_, pose)) {
      const Landmark* l = testing::match(lm, t, tol_px);
      ASSERT_NE(l, nullptr) << toString(t.role) << " at (" << t.u << ", " << t.v << ") r "
                            << t.radius_px << " not found among " << lm.count;
      EXPECT_EQ(l->role, testing::expectedRole(t.role)) << toString(t.role) << " at " << t.u;
      EXPECT_NEAR(l->radius_px, t.radius_px, 0.15 * t.radius_px);
      EXPECT_GT(l->score, 0.0F);
      EXPECT_LE(l->score, 1.0F);
    }
  }

  TargetGeometry target_ = TargetGeometry::defaultA3();
  render::PinholeIntrinsics cam_{};
};

TEST_F(DetectorTest, CreateRefusesBadConfiguration) {
  DetectorConfig zero;
  zero.max_candidates = 0;
  auto d0 = Detector::create(zero, target_, 640, 480);
  ASSERT_FALSE(d0);
  EXPECT_TRUE(contains(d0.error().message, "max_candidates")) << d0.error().message;

  DetectorConfig many;
  many.max_candidates = 65;
  auto d1 = Detector::create(many, target_, 640, 480);
  ASSERT_FALSE(d1);
  EXPECT_TRUE(contains(d1.error().message, "max_candidates")) << d1.error().message;

  TargetGeometry bad = target_;
  bad.patterns[1].radius_m = -0.05;
  auto d2 = Detector::create(DetectorConfig{}, bad, 640, 480);
  ASSERT_FALSE(d2);
  EXPECT_TRUE(contains(d2.error().message, "target")) << d2.error().message;
  EXPECT_TRUE(contains(d2.error().message, "patterns[1].radius_m")) << d2.error().message;

  DetectorConfig windows;
  windows.response.windows = {7, 10, 14, 20, 28, 48};
  windows.response.num_windows = 6;
  auto d3 = Detector::create(windows, target_, 640, 480);
  ASSERT_FALSE(d3);
  EXPECT_TRUE(contains(d3.error().message, "windows")) << d3.error().message;

  auto d4 = Detector::create(DetectorConfig{}, target_, 0, 480);
  ASSERT_FALSE(d4);
  EXPECT_TRUE(contains(d4.error().message, "0x480")) << d4.error().message;
}

TEST_F(DetectorTest, FindsTheThreePatternsOfARender) {
  auto det = make();
  ASSERT_NE(det, nullptr);
  for (const Eigen::Isometry3d& pose :
       {render::poseFacingCamera(1.0),
        render::poseFacingCamera(1.6, 20.0 * kDeg, 30.0 * kDeg, 0.1)}) {
    const Image<std::uint8_t> img = render::renderTarget(target_, cam_, pose);
    LandmarkList lm;
    ASSERT_TRUE(det->detect(img.view(), {}, lm));
    EXPECT_EQ(lm.count, 3);
    EXPECT_EQ(lm.overflow, 0);
    expectAllThree(lm, pose, 1.0);
    for (int i = 1; i < lm.count; ++i) EXPECT_GE(lm[i - 1].score, lm[i].score);
  }
}

TEST_F(DetectorTest, RoisAroundThePatternsGiveTheFullFrameLandmarks) {
  const Eigen::Isometry3d pose = render::poseFacingCamera(1.2, 10.0 * kDeg, 0.0, 0.05, 0.02);
  const Image<std::uint8_t> img = render::renderTarget(target_, cam_, pose);
  const auto truth = testing::projectPatterns(target_, cam_, pose);
  auto full_det = make();
  auto roi_det = make();  // a fresh one: nothing left over from a full-frame load
  ASSERT_NE(full_det, nullptr);
  ASSERT_NE(roi_det, nullptr);
  LandmarkList full;
  ASSERT_TRUE(full_det->detect(img.view(), {}, full));
  expectAllThree(full, pose, 1.0);
  const std::vector<Rect> rois{roiAround(truth[0]), roiAround(truth[1]), roiAround(truth[2])};
  LandmarkList part;
  ASSERT_TRUE(roi_det->detect(img.view(), rois, part));
  EXPECT_EQ(part.count, full.count);
  for (const Landmark& f : full) {
    const Landmark* p = nullptr;
    for (const Landmark& q : part)
      if (std::hypot(q.x - f.x, q.y - f.y) < 0.05F) p = &q;
    ASSERT_NE(p, nullptr) << "full-frame landmark (" << f.x << ", " << f.y << ") not in ROIs";
    EXPECT_EQ(p->role, f.role);
    EXPECT_NEAR(p->radius_px, f.radius_px, 0.05F);
    EXPECT_NEAR(p->score, f.score, 1e-4F);
  }
  // The same detector, full frame then ROIs (stale data outside the ROIs): still the same.
  LandmarkList again;
  ASSERT_TRUE(full_det->detect(img.view(), rois, again));
  ASSERT_EQ(again.count, part.count);
  for (int i = 0; i < part.count; ++i) {
    EXPECT_NEAR(again[i].x, part[i].x, 0.05F);
    EXPECT_NEAR(again[i].y, part[i].y, 0.05F);
  }
}

// A ParallelFor that runs the items out of order: even ones on a second thread, odd ones on
// the caller in reverse. The detector must not depend on the order or the thread.
class ScrambledParallelFor final : public ParallelFor {
 public:
  void run(int n, Task fn, void* ctx) noexcept override {
    ++jobs;
    items += n;
    std::thread evens([&] {
      for (int i = 0; i < n; i += 2) fn(ctx, i);
    });
    for (int i = n - 1 - ((n - 1) % 2 == 0 ? 1 : 0); i >= 0; i -= 2) fn(ctx, i);
    evens.join();
  }
  int jobs = 0;
  int items = 0;
};

bool sameLandmarks(const LandmarkList& a, const LandmarkList& b) {
  if (a.count != b.count || a.overflow != b.overflow) return false;
  for (int i = 0; i < a.count; ++i) {
    const Landmark& x = a[i];
    const Landmark& y = b[i];
    if (x.x != y.x || x.y != y.y || x.score != y.score || x.radius_px != y.radius_px ||
        x.minor_px != y.minor_px || x.role != y.role || x.window != y.window) {
      return false;
    }
  }
  return true;
}

// The full frame's coarse pass split over threads gives the serial landmarks bit for bit, at
// heights the bands do not divide evenly; ROI frames do not use the threads.
TEST_F(DetectorTest, ParallelCoarsePassGivesTheSerialLandmarks) {
  ScrambledParallelFor parallel;
  int frames = 0;
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{320, 241}, std::pair{200, 17}}) {
    render::PinholeIntrinsics cam = cam_;
    cam.width = w;
    cam.height = h;
    cam.cx = 0.5 * w;
    cam.cy = 0.5 * h;
    auto serial = make(DetectorConfig{}, 640, 480);
    auto split = make(DetectorConfig{}, 640, 480);
    ASSERT_NE(serial, nullptr);
    ASSERT_NE(split, nullptr);
    split->setParallel(&parallel);
    for (const Eigen::Isometry3d& pose :
         {render::poseFacingCamera(1.0),
          render::poseFacingCamera(1.6, 20.0 * kDeg, 30.0 * kDeg, 0.1),
          render::poseFacingCamera(3.0, 0.0, 10.0 * kDeg, -0.2, 0.1)}) {
      render::RenderOptions opt;
      opt.noise_sigma_dn = 2.0F;
      opt.seed = static_cast<std::uint64_t>(++frames);
      const Image<std::uint8_t> img = render::renderTarget(target_, cam, pose, opt);
      LandmarkList a;
      LandmarkList b;
      ASSERT_TRUE(serial->detect(img.view(), {}, a));
      ASSERT_TRUE(split->detect(img.view(), {}, b));
      EXPECT_TRUE(sameLandmarks(a, b)) << w << "x" << h << ": " << a.count << " vs " << b.count;
      if (w == 640) {
        EXPECT_GE(a.count, 1);
      }
      // The coarse rows of the response maps are the same too (the refined windows are).
      const ImageView<const float> ra = serial->response();
      const ImageView<const float> rb = split->response();
      for (int y = 0; y < h; y += serial->config().coarse_row_step) {
        for (int x = 0; x < w; ++x) {
          ASSERT_EQ(ra.at(x, y), rb.at(x, y)) << w << "x" << h << " at " << x << ", " << y;
        }
      }
    }
  }
  EXPECT_EQ(parallel.jobs, frames);  // one split per full frame
  EXPECT_EQ(parallel.items, 8 * frames);
  const Image<std::uint8_t> img =
      render::renderTarget(target_, cam_, render::poseFacingCamera(1.2));
  const std::vector<Rect> rois{Rect{300, 200, 100, 100}};
  auto det = make();
  ASSERT_NE(det, nullptr);
  det->setParallel(&parallel);
  LandmarkList lm;
  ASSERT_TRUE(det->detect(img.view(), rois, lm));
  EXPECT_EQ(parallel.jobs, frames);
}

TEST_F(DetectorTest, RoisWithoutTheTargetFindNothing) {
  const Eigen::Isometry3d pose = render::poseFacingCamera(1.0);
  const Image<std::uint8_t> img = render::renderTarget(target_, cam_, pose);
  auto det = make();
  ASSERT_NE(det, nullptr);
  // The sheet spans about u 245..395, v 80..290: these see only background.
  const std::vector<Rect> rois{
      {0, 0, 100, 100}, {530, 370, 100, 100}, {20, 360, 100, 100}, {-50, 200, 100, 100}};
  LandmarkList lm;
  ASSERT_TRUE(det->detect(img.view(), rois, lm));
  EXPECT_EQ(lm.count, 0);
  // ROIs entirely outside the frame: nothing, and no error.
  const std::vector<Rect> outside{{700, 0, 100, 100}, {-300, -300, 100, 100}};
  ASSERT_TRUE(det->detect(img.view(), outside, lm));
  EXPECT_EQ(lm.count, 0);
}

TEST_F(DetectorTest, RefusesLargerAndEmptyFrames) {
  auto det = make(DetectorConfig{}, 320, 240);
  ASSERT_NE(det, nullptr);
  const Image<std::uint8_t> big(641, 480, 128);
  LandmarkList lm;
  lm.count = 5;  // stale content must be cleared even on error
  const Status s = det->detect(big.view(), {}, lm);
  ASSERT_FALSE(s);
  EXPECT_TRUE(contains(s.error().message, "641x480")) << s.error().message;
  EXPECT_EQ(lm.count, 0);
  const Image<std::uint8_t> wide(321, 10, 128);  // only one dimension too large
  const Status sw = det->detect(wide.view(), {}, lm);
  ASSERT_FALSE(sw);
  EXPECT_TRUE(contains(sw.error().message, "321x10")) << sw.error().message;
  const Status se = det->detect(ImageView<const std::uint8_t>{}, {}, lm);
  ASSERT_FALSE(se);
  EXPECT_TRUE(contains(se.error().message, "empty")) << se.error().message;
  // A smaller frame than configured is fine.
  const Image<std::uint8_t> small(200, 100, 128);
  EXPECT_TRUE(det->detect(small.view(), {}, lm));
  EXPECT_EQ(lm.count, 0);
}

// Range 1 m: a small pattern (R = 25 px) centred 10 px from the edge. The large one (R = 50 px)
// is then 55 px from the edge (its paper margin, to 1.25 R, is cut by the frame on 2 of the
// estimator's 16 rays), the other small one 100 px: both must still be found.
TEST_F(DetectorTest, TargetAtTheImageBorderDoesNotCrash) {
  const double range = 1.0;
  const double ox = (10.0 - cam_.cx) * range / cam_.fx + 0.090;
  const Eigen::Isometry3d pose = render::poseFacingCamera(range, 0.0, 0.0, ox, 0.0);
  const auto truth = testing::projectPatterns(target_, cam_, pose);
  ASSERT_NEAR(truth[1].u, 10.0, 1e-6);
  const Image<std::uint8_t> img = render::renderTarget(target_, cam_, pose);
  auto det = make();
  ASSERT_NE(det, nullptr);
  LandmarkList lm;
  ASSERT_TRUE(det->detect(img.view(), {}, lm));
  for (const std::size_t i : {0U, 2U}) {
    const Landmark* l = testing::match(lm, truth[i], 1.0);
    EXPECT_NE(l, nullptr) << toString(truth[i].role) << " at " << truth[i].u << " (" << lm.count
                          << " found, " << det->rejectedCandidates() << " rejected)";
  }
  // Mirrored: the right small pattern 10 px from the right edge, and one at the bottom.
  const double ox_r =
      (static_cast<double>(cam_.width - 1) - 10.0 - cam_.cx) * range / cam_.fx - 0.090;
  const Eigen::Isometry3d right = render::poseFacingCamera(range, 0.0, 0.0, ox_r, 0.0);
  const auto truth_r = testing::projectPatterns(target_, cam_, right);
  ASSERT_NEAR(truth_r[2].u, cam_.width - 11.0, 1e-6);
  const Image<std::uint8_t> img_r = render::renderTarget(target_, cam_, right);
  ASSERT_TRUE(det->detect(img_r.view(), {}, lm));
  for (const std::size_t i : {0U, 1U}) {
    EXPECT_NE(testing::match(lm, truth_r[i], 1.0), nullptr) << toString(truth_r[i].role);
  }
  const double oy_b =
      (static_cast<double>(cam_.height - 1) - 10.0 - cam_.cy) * range / cam_.fy - 0.051962;
  const Eigen::Isometry3d bottom = render::poseFacingCamera(range, 0.0, 0.0, 0.0, oy_b);
  const auto truth_b = testing::projectPatterns(target_, cam_, bottom);
  ASSERT_NEAR(truth_b[1].v, cam_.height - 11.0, 1e-6);
  const Image<std::uint8_t> img_b = render::renderTarget(target_, cam_, bottom);
  ASSERT_TRUE(det->detect(img_b.view(), {}, lm));
  EXPECT_NE(testing::match(lm, truth_b[0], 1.0), nullptr) << "large, small ones at the bottom";
  // ROIs hanging over the border around the cut pattern.
  const std::vector<Rect> rois{roiAround(truth[0]), roiAround(truth[1]), roiAround(truth[2])};
  ASSERT_TRUE(det->detect(img.view(), rois, lm));
  EXPECT_NE(testing::match(lm, truth[0], 1.0), nullptr);
  EXPECT_NE(testing::match(lm, truth[2], 1.0), nullptr);
}

TEST_F(DetectorTest, PaperModeFindsTheLargePatternUpClose) {
  DetectorConfig config;
  config.paper_mode = true;
  auto det = make(config);
  ASSERT_NE(det, nullptr);
  const Eigen::Isometry3d pose = render::poseFacingCamera(1.0);  // large r = 50 px
  const auto truth = testing::projectPatterns(target_, cam_, pose);
  ASSERT_GE(truth[0].radius_px, 40.0);
  const Image<std::uint8_t> img = render::renderTarget(target_, cam_, pose);
  LandmarkList lm;
  ASSERT_TRUE(det->detect(img.view(), {}, lm));
  ASSERT_GT(lm.count, 0);
  const Landmark* l = testing::match(lm, truth[0], 1.5);
  ASSERT_NE(l, nullptr) << lm.count << " landmarks, strongest at (" << lm[0].x << ", " << lm[0].y
                        << ")";
  EXPECT_EQ(l->window, config.paper.window);
  EXPECT_GE(l->score, config.paper_threshold);
  // The response map is the paper's M: its maximum near the large pattern's centre.
  const ImageView<const float> m = det->response();
  const int ux = static_cast<int>(std::lround(truth[0].u));
  const int uy = static_cast<int>(std::lround(truth[0].v));
  EXPECT_GE(m.at(ux, uy), config.paper_threshold);
}

}  // namespace
}  // namespace ssl::detect
