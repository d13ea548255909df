// CameraModel: known values against the OpenCV formulas, round trips, field-of-view limit,
// validation, scaling and ROI shifts.
#include "geometry/camera_model.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace ssl::geometry {
namespace {

struct ModelCase {
  std::string name;
  DistortionModel model;
  std::vector<double> coefficients;
  double f_px;
};

CameraIntrinsics intrinsicsFor(double f_px) {
  // Principal point off the image centre so that a sign or axis swap shows.
  return CameraIntrinsics{640, 480, f_px, f_px * 1.002, 322.4, 236.9};
}

CameraModel makeCamera(const ModelCase& c) {
  Result<CameraModel> camera = CameraModel::create(intrinsicsFor(c.f_px), c.model, c.coefficients);
  EXPECT_TRUE(camera.ok()) << c.name << ": " << (camera.ok() ? "" : camera.error().message);
  return std::move(camera).value();
}

// The typical calibrations of the brief; unproject must succeed over all of their images.
std::vector<ModelCase> typicalCases() {
  return {
      {"PlumbBob", DistortionModel::kPlumbBob, {-0.28, 0.07, 2e-4, -1e-4, 0.0}, 500.0},
      {"PlumbBobMild", DistortionModel::kPlumbBob, {-0.04, 0.01, 1e-4, 5e-5, -0.002}, 500.0},
      {"PlumbBobZero", DistortionModel::kPlumbBob, {0.0, 0.0, 0.0, 0.0, 0.0}, 500.0},
      {"Equidistant", DistortionModel::kEquidistant, {0.05, -0.01, 0.002, -0.0005}, 280.0},
      {"None", DistortionModel::kNone, {}, 500.0},
  };
}

// Pixels every 8 px over the whole image, plus the last row and column.
std::vector<Eigen::Vector2d> imageGrid(int width, int height) {
  std::vector<double> us;
  std::vector<double> vs;
  for (int u = 0; u < width; u += 8) us.push_back(u);
  for (int v = 0; v < height; v += 8) vs.push_back(v);
  us.push_back(width - 1);
  vs.push_back(height - 1);
  std::vector<Eigen::Vector2d> grid;
  for (double v : vs) {
    for (double u : us) grid.emplace_back(u, v);
  }
  return grid;
}

double angleBetweenRad(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// OpenCV's plumb_bob distortion of a normalised point, written out independently.
Eigen::Vector2d opencvPlumbBob(const std::vector<double>& d, double x, double y) {
  const double k1 = d[0], k2 = d[1], p1 = d[2], p2 = d[3], k3 = d[4];
  const double r2 = x * x + y * y;
  const double radial = 1 + k1 * r2 + k2 * r2 * r2 + k3 * r2 * r2 * r2;
  return {x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
          y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y};
}

// OpenCV fisheye's distorted normalised point of a camera-frame point.
Eigen::Vector2d opencvFisheye(const std::vector<double>& k, const Eigen::Vector3d& p) {
  const double r = std::sqrt(p.x() * p.x() + p.y() * p.y());
  const double theta = std::atan2(r, p.z());
  const double t2 = theta * theta;
  const double theta_d =
      theta * (1 + k[0] * t2 + k[1] * t2 * t2 + k[2] * t2 * t2 * t2 + k[3] * t2 * t2 * t2 * t2);
  return {p.x() / r * theta_d, p.y() / r * theta_d};
}

class TypicalModelTest : public ::testing::TestWithParam<ModelCase> {};

TEST_P(TypicalModelTest, UnprojectSucceedsOverTheImageAndReprojects) {
  const CameraModel camera = makeCamera(GetParam());
  int checked = 0;
  for (const Eigen::Vector2d& px : imageGrid(640, 480)) {
    const std::optional<Eigen::Vector3d> bearing = camera.unproject(px);
    ASSERT_TRUE(bearing.has_value()) << "pixel " << px.transpose();
    EXPECT_NEAR(bearing->norm(), 1.0, 1e-12);
    const std::optional<Eigen::Vector2d> back = camera.project(*bearing);
    ASSERT_TRUE(back.has_value()) << "pixel " << px.transpose();
    EXPECT_LT((*back - px).norm(), 1e-6) << "pixel " << px.transpose();
    ++checked;
  }
  EXPECT_EQ(checked, 81 * 61);
}

TEST_P(TypicalModelTest, ProjectThenUnprojectGivesTheBearing) {
  const CameraModel camera = makeCamera(GetParam());
  const CameraIntrinsics k = camera.intrinsics();
  // Directions an ideal pinhole would see over the image, at an arbitrary depth.
  for (const Eigen::Vector2d& px : imageGrid(640, 480)) {
    const Eigen::Vector3d p =
        3.7 * Eigen::Vector3d((px.x() - k.cx) / k.fx, (px.y() - k.cy) / k.fy, 1.0);
    const std::optional<Eigen::Vector2d> pixel = camera.project(p);
    ASSERT_TRUE(pixel.has_value()) << "point " << p.transpose();
    const std::optional<Eigen::Vector3d> bearing = camera.unproject(*pixel);
    ASSERT_TRUE(bearing.has_value()) << "point " << p.transpose();
    EXPECT_LT(angleBetweenRad(*bearing, p.normalized()), 1e-9) << "point " << p.transpose();
  }
}

TEST_P(TypicalModelTest, UndistortPointIsTheIdealPinholePixel) {
  const ModelCase& c = GetParam();
  const CameraModel camera = makeCamera(c);
  const CameraModel ideal = makeCamera({"ideal", DistortionModel::kNone, {}, c.f_px});
  const CameraIntrinsics k = camera.intrinsics();
  for (const Eigen::Vector2d& px : imageGrid(640, 480)) {
    const std::optional<Eigen::Vector2d> undistorted = camera.undistortPoint(px);
    const std::optional<Eigen::Vector3d> bearing = camera.unproject(px);
    ASSERT_TRUE(undistorted.has_value() && bearing.has_value()) << "pixel " << px.transpose();
    const std::optional<Eigen::Vector2d> expected = ideal.project(*bearing);
    ASSERT_TRUE(expected.has_value());
    EXPECT_LT((*undistorted - *expected).norm(), 1e-9) << "pixel " << px.transpose();
  }
  // Independently of unproject(): the pixel of a point, undistorted, is its pinhole pixel.
  for (double x : {-0.6, -0.2, 0.0, 0.35, 0.6}) {
    for (double y : {-0.45, 0.0, 0.1, 0.45}) {
      const std::optional<Eigen::Vector2d> pixel = camera.project({2 * x, 2 * y, 2.0});
      ASSERT_TRUE(pixel.has_value());
      const std::optional<Eigen::Vector2d> undistorted = camera.undistortPoint(*pixel);
      ASSERT_TRUE(undistorted.has_value());
      EXPECT_NEAR(undistorted->x(), k.fx * x + k.cx, 1e-6);
      EXPECT_NEAR(undistorted->y(), k.fy * y + k.cy, 1e-6);
    }
  }
}

TEST_P(TypicalModelTest, PointsBehindTheCameraAreRefused) {
  const CameraModel camera = makeCamera(GetParam());
  EXPECT_FALSE(camera.project({0.0, 0.0, -1.0}).has_value());
  EXPECT_FALSE(camera.project({0.0, 0.0, 0.0}).has_value());
  EXPECT_FALSE(camera.project({0.1, -0.2, std::nan("")}).has_value());
  if (GetParam().model != DistortionModel::kEquidistant) {
    EXPECT_FALSE(camera.project({0.3, 0.2, -2.0}).has_value());
    EXPECT_FALSE(camera.project({0.3, 0.2, 0.0}).has_value());
  }
  EXPECT_FALSE(camera.unproject({std::nan(""), 10.0}).has_value());
}

INSTANTIATE_TEST_SUITE_P(Typical, TypicalModelTest, ::testing::ValuesIn(typicalCases()),
                         [](const auto& test_info) { return test_info.param.name; });

TEST(CameraModelTest, ZeroDistortionIsThePinhole) {
  for (DistortionModel model : {DistortionModel::kNone, DistortionModel::kPlumbBob}) {
    const std::vector<double> zeros(model == DistortionModel::kNone ? 0 : 5, 0.0);
    const CameraModel camera = makeCamera({"zero", model, zeros, 500.0});
    const CameraIntrinsics k = camera.intrinsics();
    for (double x : {-0.7, -0.1, 0.0, 0.25, 0.9}) {
      for (double y : {-0.5, 0.0, 0.3}) {
        const std::optional<Eigen::Vector2d> pixel = camera.project({x, y, 1.0});
        ASSERT_TRUE(pixel.has_value());
        EXPECT_NEAR(pixel->x(), k.fx * x + k.cx, 1e-9);
        EXPECT_NEAR(pixel->y(), k.fy * y + k.cy, 1e-9);
        // Depth does not matter.
        const std::optional<Eigen::Vector2d> far = camera.project({5 * x, 5 * y, 5.0});
        ASSERT_TRUE(far.has_value());
        EXPECT_LT((*far - *pixel).norm(), 1e-9);
      }
    }
  }
}

TEST(CameraModelTest, PlumbBobMatchesTheOpenCvFormula) {
  const ModelCase c = typicalCases()[0];
  const CameraModel camera = makeCamera(c);
  const CameraIntrinsics k = camera.intrinsics();
  for (double x : {-0.7, -0.3, 0.0, 0.2, 0.65}) {
    for (double y : {-0.5, -0.05, 0.0, 0.4}) {
      const Eigen::Vector2d d = opencvPlumbBob(c.coefficients, x, y);
      const std::optional<Eigen::Vector2d> pixel = camera.project({3 * x, 3 * y, 3.0});
      ASSERT_TRUE(pixel.has_value());
      EXPECT_NEAR(pixel->x(), k.fx * d.x() + k.cx, 1e-9);
      EXPECT_NEAR(pixel->y(), k.fy * d.y() + k.cy, 1e-9);
    }
  }
}

TEST(CameraModelTest, EquidistantMatchesTheOpenCvFisheyeFormula) {
  const ModelCase c = typicalCases()[3];
  const CameraModel camera = makeCamera(c);
  const CameraIntrinsics k = camera.intrinsics();
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.3, -0.2, 1.0), Eigen::Vector3d(-2.0, 1.5, 1.0),
        Eigen::Vector3d(1.0, 0.4, 0.1), Eigen::Vector3d(0.5, 0.5, -0.2)}) {
    const Eigen::Vector2d d = opencvFisheye(c.coefficients, p);
    const std::optional<Eigen::Vector2d> pixel = camera.project(p);
    ASSERT_TRUE(pixel.has_value()) << p.transpose();
    EXPECT_NEAR(pixel->x(), k.fx * d.x() + k.cx, 1e-9);
    EXPECT_NEAR(pixel->y(), k.fy * d.y() + k.cy, 1e-9);
  }
  const std::optional<Eigen::Vector2d> centre = camera.project({0.0, 0.0, 4.0});
  ASSERT_TRUE(centre.has_value());
  EXPECT_NEAR(centre->x(), k.cx, 1e-12);
  EXPECT_NEAR(centre->y(), k.cy, 1e-12);
}

// The radial derivative d(theta_d)/d(theta) of the equidistant polynomial, written out.
double fisheyeDerivative(const std::vector<double>& k, double t) {
  const double t2 = t * t;
  return 1 + 3 * k[0] * t2 + 5 * k[1] * t2 * t2 + 7 * k[2] * t2 * t2 * t2 +
         9 * k[3] * t2 * t2 * t2 * t2;
}

TEST(CameraModelTest, EquidistantFieldOfViewEndsWhereThePolynomialFolds) {
  const ModelCase c = typicalCases()[3];
  const CameraModel camera = makeCamera(c);
  const double limit_rad = camera.maxFieldAngle_rad();
  ASSERT_GT(limit_rad, 0.0);
  ASSERT_LT(limit_rad, std::numbers::pi);
  EXPECT_GT(fisheyeDerivative(c.coefficients, limit_rad * (1 - 1e-6)), 0.0);
  EXPECT_LE(fisheyeDerivative(c.coefficients, limit_rad * (1 + 1e-4)), 0.0);
  // Monotonic all the way from the axis to the limit.
  for (int i = 0; i < 1000; ++i) {
    const double t = limit_rad * (1 - 1e-6) * i / 1000;
    ASSERT_GT(fisheyeDerivative(c.coefficients, t), 0.0) << t;
  }

  // Directions inside the limit project, also behind the image plane, and come back.
  for (double theta : {0.3, 1.2, 0.5 * (std::numbers::pi / 2 + limit_rad), 0.999 * limit_rad}) {
    const Eigen::Vector3d p(std::sin(theta) * 0.6, std::sin(theta) * -0.8, std::cos(theta));
    const std::optional<Eigen::Vector2d> pixel = camera.project(2.5 * p);
    ASSERT_TRUE(pixel.has_value()) << theta;
    const std::optional<Eigen::Vector3d> bearing = camera.unproject(*pixel);
    ASSERT_TRUE(bearing.has_value()) << theta;
    EXPECT_LT(angleBetweenRad(*bearing, p), 1e-9) << theta;
  }
  // Beyond it, nothing.
  const double beyond = 0.5 * (limit_rad + std::numbers::pi);
  EXPECT_FALSE(camera.project({std::sin(beyond), 0.0, std::cos(beyond)}).has_value());
  // A pixel whose distorted radius is past the fold's maximum.
  const double t2 = limit_rad * limit_rad;
  const auto& k = c.coefficients;
  const double theta_d_max =
      limit_rad * (1 + k[0] * t2 + k[1] * t2 * t2 + k[2] * t2 * t2 * t2 + k[3] * t2 * t2 * t2 * t2);
  const CameraIntrinsics in = camera.intrinsics();
  EXPECT_FALSE(camera.unproject({in.cx + 1.01 * theta_d_max * in.fx, in.cy}).has_value());
}

TEST(CameraModelTest, StrongPlumbBobRefusesPixelsBeyondTheFold) {
  const ModelCase c{"Strong", DistortionModel::kPlumbBob, {-0.6, 0.0, 0.0, 0.0, 0.0}, 500.0};
  const CameraModel camera = makeCamera(c);
  const CameraIntrinsics k = camera.intrinsics();
  // r (1 - 0.6 r^2) peaks where 1 - 1.8 r^2 = 0.
  const double r_fold = std::sqrt(1.0 / 1.8);
  const double r_d_max = r_fold * (1 - 0.6 * r_fold * r_fold);
  EXPECT_NEAR(camera.maxFieldAngle_rad(), std::atan(r_fold), 1e-6);

  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(0, 0), Eigen::Vector2d(639, 0),
                                        Eigen::Vector2d(0, 479), Eigen::Vector2d(639, 479)}) {
    EXPECT_FALSE(camera.unproject(corner).has_value()) << corner.transpose();
    EXPECT_FALSE(camera.undistortPoint(corner).has_value()) << corner.transpose();
  }
  int inside = 0;
  int refused = 0;
  for (const Eigen::Vector2d& px : imageGrid(640, 480)) {
    const double r_d = std::hypot((px.x() - k.cx) / k.fx, (px.y() - k.cy) / k.fy);
    const std::optional<Eigen::Vector3d> bearing = camera.unproject(px);
    if (r_d > r_d_max * (1 + 1e-9)) {
      EXPECT_FALSE(bearing.has_value()) << "pixel " << px.transpose();
    } else if (r_d < 0.95 * r_d_max) {
      EXPECT_TRUE(bearing.has_value()) << "pixel " << px.transpose();
    }
    if (!bearing) {
      ++refused;
      continue;
    }
    ++inside;
    // Whatever is returned is right: it reprojects, and lies inside the fold.
    const std::optional<Eigen::Vector2d> back = camera.project(*bearing);
    ASSERT_TRUE(back.has_value()) << "pixel " << px.transpose();
    EXPECT_LT((*back - px).norm(), 1e-6) << "pixel " << px.transpose();
    EXPECT_LT(std::hypot(bearing->x(), bearing->y()) / bearing->z(), r_fold);
  }
  EXPECT_GT(inside, 0);
  EXPECT_GT(refused, 0);
  // Points beyond the fold do not project either.
  EXPECT_FALSE(camera.project({1.1 * r_fold, 0.0, 1.0}).has_value());
  EXPECT_TRUE(camera.project({0.9 * r_fold, 0.0, 1.0}).has_value());
}

TEST(CameraModelTest, CreateRefusesBadIntrinsics) {
  const std::vector<double> d{-0.28, 0.07, 2e-4, -1e-4, 0.0};
  const auto refused = [&](CameraIntrinsics k, const std::string& field) {
    Result<CameraModel> camera = CameraModel::create(k, DistortionModel::kPlumbBob, d);
    ASSERT_FALSE(camera.ok()) << field;
    EXPECT_NE(camera.error().message.find(field), std::string::npos) << camera.error().message;
  };
  const CameraIntrinsics good = intrinsicsFor(500.0);
  ASSERT_TRUE(CameraModel::create(good, DistortionModel::kPlumbBob, d).ok());
  CameraIntrinsics k = good;
  k.fx = 0.0;
  refused(k, "fx");
  k.fx = std::nan("");
  refused(k, "fx");
  k = good;
  k.fy = -500.0;
  refused(k, "fy");
  k = good;
  k.fy = std::numeric_limits<double>::infinity();
  refused(k, "fy");
  k = good;
  k.cx = std::nan("");
  refused(k, "cx");
  k = good;
  k.width = 0;
  refused(k, "width");
}

TEST(CameraModelTest, CreateChecksTheCoefficientCount) {
  const CameraIntrinsics k = intrinsicsFor(500.0);
  const auto refused = [&](DistortionModel model, const std::vector<double>& d) {
    Result<CameraModel> camera = CameraModel::create(k, model, d);
    ASSERT_FALSE(camera.ok()) << d.size();
    EXPECT_NE(camera.error().message.find("distortion_coefficients"), std::string::npos)
        << camera.error().message;
  };
  refused(DistortionModel::kPlumbBob, {0.1, 0.0, 0.0});
  refused(DistortionModel::kPlumbBob, std::vector<double>(8, 0.0));
  refused(DistortionModel::kPlumbBob, {});
  refused(DistortionModel::kEquidistant, {0.1, 0.0, 0.0, 0.0, 0.0});
  refused(DistortionModel::kEquidistant, {0.1, 0.0, 0.0});
  refused(DistortionModel::kNone, {0.1});
  refused(DistortionModel::kPlumbBob, {0.1, std::nan(""), 0.0, 0.0, 0.0});

  // Four plumb_bob coefficients mean k3 = 0.
  const std::vector<double> d4{-0.28, 0.07, 2e-4, -1e-4};
  Result<CameraModel> four = CameraModel::create(k, DistortionModel::kPlumbBob, d4);
  ASSERT_TRUE(four.ok());
  ASSERT_EQ(four->coefficients().size(), 5U);
  EXPECT_EQ(four->coefficients()[4], 0.0);
  const CameraModel five = makeCamera(typicalCases()[0]);
  const std::optional<Eigen::Vector2d> a = four->project({0.4, -0.3, 1.0});
  const std::optional<Eigen::Vector2d> b = five.project({0.4, -0.3, 1.0});
  ASSERT_TRUE(a.has_value() && b.has_value());
  EXPECT_LT((*a - *b).norm(), 1e-12);
}

TEST(CameraModelTest, AccessorsReturnWhatWasGiven) {
  const ModelCase c = typicalCases()[3];
  const CameraModel camera = makeCamera(c);
  EXPECT_EQ(camera.model(), DistortionModel::kEquidistant);
  ASSERT_EQ(camera.coefficients().size(), c.coefficients.size());
  for (std::size_t i = 0; i < c.coefficients.size(); ++i) {
    EXPECT_EQ(camera.coefficients()[i], c.coefficients[i]);
  }
  EXPECT_EQ(camera.intrinsics().fx, 280.0);
  EXPECT_EQ(camera.intrinsics().width, 640);
  EXPECT_EQ(makeCamera(typicalCases()[4]).maxFieldAngle_rad(), std::numbers::pi / 2);
}

TEST(CameraModelTest, ScaledProjectsToTheScaledPixel) {
  for (const ModelCase& c : typicalCases()) {
    const CameraModel camera = makeCamera(c);
    Result<CameraModel> half = camera.scaled(320, 240);
    ASSERT_TRUE(half.ok()) << c.name;
    EXPECT_EQ(half->intrinsics().width, 320);
    EXPECT_EQ(half->intrinsics().height, 240);
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(0.3, -0.2, 1.0), Eigen::Vector3d(-0.5, 0.4, 1.3),
          Eigen::Vector3d(0.0, 0.0, 2.0)}) {
      const std::optional<Eigen::Vector2d> full_px = camera.project(p);
      const std::optional<Eigen::Vector2d> half_px = half->project(p);
      ASSERT_TRUE(full_px.has_value() && half_px.has_value()) << c.name;
      EXPECT_NEAR(half_px->x(), (full_px->x() + 0.5) / 2 - 0.5, 1e-9) << c.name;
      EXPECT_NEAR(half_px->y(), (full_px->y() + 0.5) / 2 - 0.5, 1e-9) << c.name;
    }
  }
  const CameraModel camera = makeCamera(typicalCases()[0]);
  EXPECT_FALSE(camera.scaled(640, 360).ok());  // 4:3 -> 16:9
  EXPECT_FALSE(camera.scaled(0, 0).ok());
  EXPECT_TRUE(camera.scaled(1280, 960).ok());
}

TEST(CameraModelTest, ShiftedProjectsIntoTheCrop) {
  for (const ModelCase& c : typicalCases()) {
    const CameraModel camera = makeCamera(c);
    const CameraModel roi = camera.shifted(100, 50);
    for (const Eigen::Vector3d& p :
         {Eigen::Vector3d(0.3, -0.2, 1.0), Eigen::Vector3d(-0.5, 0.4, 1.3),
          Eigen::Vector3d(0.0, 0.0, 2.0)}) {
      const std::optional<Eigen::Vector2d> full_px = camera.project(p);
      const std::optional<Eigen::Vector2d> roi_px = roi.project(p);
      ASSERT_TRUE(full_px.has_value() && roi_px.has_value()) << c.name;
      EXPECT_NEAR(roi_px->x(), full_px->x() - 100, 1e-9) << c.name;
      EXPECT_NEAR(roi_px->y(), full_px->y() - 50, 1e-9) << c.name;
      // And back: the crop pixel has the full-frame pixel's bearing.
      const std::optional<Eigen::Vector3d> bearing = roi.unproject(*roi_px);
      ASSERT_TRUE(bearing.has_value()) << c.name;
      EXPECT_LT(angleBetweenRad(*bearing, p), 1e-9) << c.name;
    }
  }
}

}  // namespace
}  // namespace ssl::geometry
