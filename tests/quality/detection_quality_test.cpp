// Detection quality on rendered targets: geometry sweep, range limits and degradations.
//
// These are the acceptance figures, measured on renders (render/target_renderer):
// each test prints what it measured, then asserts the goal. Deterministic (fixed seeds).
#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <optional>
#include <ostream>
#include <vector>

#include "render_cases.hpp"

namespace ssl::detect {
namespace {

using testing::kDeg;

struct Counts {
  int patterns = 0;
  int found = 0;    // within the position tolerance
  int role_ok = 0;  // found and with the right role
  int frames = 0;
  int frames_all3 = 0;  // all three found with the right roles
  int false_pos = 0;    // detections matching no pattern
  double max_err_px = 0.0;
};

class Quality : public ::testing::Test {
 protected:
  void SetUp() override {
    auto d = Detector::create(DetectorConfig{}, target_, cam_.width, cam_.height);
    ASSERT_TRUE(d) << d.error().message;
    detector_.emplace(std::move(*d));
  }

  // Renders one frame and scores the detections against the projected patterns that are at
  // least min_radius_px (smaller ones are neither required nor counted as false positives).
  void run(const Eigen::Isometry3d& pose, const render::RenderOptions& opt, double min_radius_px,
           double tol_px, Counts& c, bool need_roles) {
    const Image<std::uint8_t> img = render::renderTarget(target_, cam_, pose, opt);
    LandmarkList lm;
    ASSERT_TRUE(detector_->detect(img.view(), {}, lm));
    const auto truth = testing::projectPatterns(target_, cam_, pose);
    ++c.frames;
    int ok = 0;
    int required = 0;
    for (const testing::Truth& t : truth) {
      if (t.radius_px < min_radius_px) continue;
      ++required;
      ++c.patterns;
      const Landmark* l = testing::match(lm, t, tol_px);
      if (l == nullptr && c.patterns - c.found <= kMissesShown) {
        // Say what was missed, and why if we can: the best score and profile fit there.
        const RadiusEstimate re =
            probe_.estimate(floatView(img), Rect{0, 0, img.width(), img.height()},
                            static_cast<float>(t.u), static_cast<float>(t.v), 240.0F);
        const Landmark* near = testing::match(lm, t, 10.0);
        std::printf(
            "[quality]   miss %s r=%.1f px at (%.1f, %.1f): nearest detection %.2f px, "
            "response %.3f, profile fit %.2f radius %.1f, %d detections, %d rejected\n",
            toString(t.role), t.radius_px, t.u, t.v,
            near != nullptr ? std::hypot(double{near->x} - t.u, double{near->y} - t.v) : -1.0,
            double{detector_->response().at(static_cast<int>(std::lround(t.u)),
                                            static_cast<int>(std::lround(t.v)))},
            double{re.fit}, double{re.radius_px}, lm.count, detector_->rejectedCandidates());
      }
      if (l != nullptr) {
        ++c.found;
        c.max_err_px = std::max(c.max_err_px, std::hypot(double{l->x} - t.u, double{l->y} - t.v));
        if (l->role == testing::expectedRole(t.role)) {
          ++c.role_ok;
          ++ok;
        } else if (!need_roles) {
          ++ok;
        } else if (++role_errors_shown <= kMissesShown) {
          std::printf("[quality]   wrong role: %s r=%.1f px detected as %s (radius %.1f); frame:",
                      toString(t.role), t.radius_px, toString(l->role), double{l->radius_px});
          for (const Landmark& o : lm) {
            std::printf(" (%.0f,%.0f r%.1f %s)", double{o.x}, double{o.y}, double{o.radius_px},
                        toString(o.role));
          }
          std::printf("\n");
        }
      }
    }
    if (ok == required) ++c.frames_all3;
    for (const Landmark& l : lm) {
      bool near = false;
      for (const testing::Truth& t : truth) {
        near =
            near || std::hypot(double{l.x} - t.u, double{l.y} - t.v) < std::max(3.0, t.radius_px);
      }
      c.false_pos += near ? 0 : 1;
    }
  }

  static void print(const char* what, const Counts& c) {
    std::printf(
        "[quality] %-40s frames %4d  patterns %4d  found %5.1f%%  roles %5.1f%%  "
        "all-required %5.1f%%  false %d  max err %.2f px\n",
        what, c.frames, c.patterns, 100.0 * c.found / std::max(1, c.patterns),
        100.0 * c.role_ok / std::max(1, c.patterns), 100.0 * c.frames_all3 / std::max(1, c.frames),
        c.false_pos, c.max_err_px);
  }

  static constexpr int kMissesShown = 6;
  int role_errors_shown = 0;
  ImageView<const float> floatView(const Image<std::uint8_t>& img) {
    float_img_.reset(img.width(), img.height());
    for (int y = 0; y < img.height(); ++y)
      for (int x = 0; x < img.width(); ++x) float_img_.at(x, y) = img.at(x, y);
    return float_img_.view();
  }

  TargetGeometry target_ = TargetGeometry::defaultA3();
  RadiusEstimator probe_{0.5};
  Image<float> float_img_;
  render::PinholeIntrinsics cam_{};
  std::optional<Detector> detector_;
};

// All three landmarks within 1 px, roles correct, wherever the small patterns are >= 15 px,
// across in-plane rotation 0-360 deg and tilt up to 60 deg.
TEST_F(Quality, GeometrySweepSmallPatternsAtLeast15px) {
  Counts c;
  render::RenderOptions opt;
  opt.noise_sigma_dn = 1.0F;
  int k = 0;
  for (double range : {0.75, 1.0, 1.3, 1.6}) {
    for (int roll_deg = 0; roll_deg < 360; roll_deg += 30) {
      for (double tilt_deg : {0.0, 30.0, 45.0, 60.0}) {
        opt.seed = static_cast<std::uint64_t>(++k);
        // Off-centre a little, differently per frame, so the centres fall at all sub-pixel
        // phases.
        const double ox = 0.04 * std::sin(k * 1.7);
        const double oy = 0.03 * std::cos(k * 2.3);
        run(render::poseFacingCamera(range, roll_deg * kDeg, tilt_deg * kDeg, ox, oy), opt, 0.0,
            1.0, c, true);
      }
    }
  }
  print("sweep r>=15px, roll 0-360, tilt 0-60", c);
  EXPECT_EQ(c.found, c.patterns);
  EXPECT_EQ(c.role_ok, c.patterns);
  EXPECT_EQ(c.false_pos, 0);
  EXPECT_LE(c.max_err_px, 1.0);
}

// The large pattern down to an apparent radius of 6 px (~8 m with the default camera).
TEST_F(Quality, LargePatternDownTo6px) {
  Counts c;
  render::RenderOptions opt;
  opt.noise_sigma_dn = 1.0F;
  int k = 0;
  for (double radius_px : {16.0, 12.0, 10.0, 8.0, 7.0, 6.0}) {
    const double range = cam_.fx * 0.100 / radius_px;
    for (int roll_deg : {0, 50, 130, 250}) {
      for (double tilt_deg : {0.0, 25.0}) {
        opt.seed = static_cast<std::uint64_t>(++k);
        const auto pose = render::poseFacingCamera(range, roll_deg * kDeg, tilt_deg * kDeg,
                                                   0.2 * std::sin(k), 0.1 * std::cos(k));
        // Only the large pattern is required (min radius excludes the small ones).
        run(pose, opt, radius_px * 0.9, 1.0, c, false);
      }
    }
  }
  print("large pattern 16..6 px", c);
  EXPECT_EQ(c.found, c.patterns);
}

// All three patterns whenever the small ones are >= 8 px.
TEST_F(Quality, AllThreeWhenSmallAtLeast8px) {
  Counts c;
  render::RenderOptions opt;
  opt.noise_sigma_dn = 1.0F;
  int k = 0;
  for (double small_px : {14.0, 11.0, 9.5, 8.0}) {
    const double range = cam_.fx * 0.050 / small_px;
    for (int roll_deg : {0, 40, 95, 180, 275}) {
      for (double tilt_deg : {0.0, 30.0}) {
        opt.seed = static_cast<std::uint64_t>(++k);
        run(render::poseFacingCamera(range, roll_deg * kDeg, tilt_deg * kDeg, 0.1 * std::sin(k),
                                     0.05 * std::cos(k)),
            opt, 0.0, 1.0, c, true);
      }
    }
  }
  print("all three, small 14..8 px", c);
  EXPECT_EQ(c.found, c.patterns);
  EXPECT_EQ(c.role_ok, c.patterns);
}

// One degradation at a time on patterns >= 15 px: recall >= 90%.
struct Degradation {
  const char* name;
  void (*apply)(render::RenderOptions&);
  friend void PrintTo(const Degradation& d, std::ostream* os) { *os << d.name; }
};

class DegradedQuality : public Quality, public ::testing::WithParamInterface<Degradation> {};

TEST_P(DegradedQuality, RecallAtLeast90PercentOnPatternsAtLeast15px) {
  Counts c;
  int k = 0;
  for (double range : {0.8, 1.2, 1.6}) {
    for (int roll_deg : {0, 45, 100, 200, 300}) {
      for (double tilt_deg : {0.0, 30.0, 45.0}) {
        render::RenderOptions opt;
        opt.seed = static_cast<std::uint64_t>(++k);
        GetParam().apply(opt);
        run(render::poseFacingCamera(range, roll_deg * kDeg, tilt_deg * kDeg, 0.06 * std::sin(k),
                                     0.04 * std::cos(k)),
            opt, 15.0, 1.5, c, false);
      }
    }
  }
  print(GetParam().name, c);
  EXPECT_GE(c.found, 0.9 * c.patterns);
  EXPECT_EQ(c.false_pos, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Degradations, DegradedQuality,
    ::testing::Values(
        Degradation{"contrast 0.2",
                    [](render::RenderOptions& o) {
                      o.contrast = 0.2F;
                      o.noise_sigma_dn = 1.0F;
                    }},
        Degradation{"blur sigma 1.5 px",
                    [](render::RenderOptions& o) {
                      o.blur_sigma_px = 1.5F;
                      o.noise_sigma_dn = 1.0F;
                    }},
        Degradation{"noise 10 DN", [](render::RenderOptions& o) { o.noise_sigma_dn = 10.0F; }},
        // Backscatter filling half the dynamic range at ~1 m: I = I_obj e^-cr + B (1 - e^-cr).
        Degradation{"turbidity (half-range backscatter)",
                    [](render::RenderOptions& o) {
                      o.attenuation_per_m = 0.7F;
                      o.backscatter_dn = 255.0F;
                      o.noise_sigma_dn = 1.0F;
                    }},
        Degradation{"uneven spotlight",
                    [](render::RenderOptions& o) {
                      o.spot_falloff = 0.85F;
                      o.spot_x = 120.0F;
                      o.spot_y = 60.0F;
                      o.noise_sigma_dn = 1.0F;
                    }}),
    [](const ::testing::TestParamInfo<Degradation>& param_info) {
      std::string n = param_info.param.name;
      std::string out;
      for (char ch : n) {
        if (std::isalnum(static_cast<unsigned char>(ch)) != 0) out += ch;
      }
      return out;
    });

}  // namespace
}  // namespace ssl::detect
