// End-to-end tests of the ssl-detect binary: rendered frames in, JSON Lines and errors out.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "io/image_io.hpp"
#include "render/target_renderer.hpp"
#include "target/target.hpp"
#include "tool_run.hpp"

namespace ssl::app {
namespace {

std::string tempPath(const std::string& suffix) { return testing::tempPath("ssl_detect_", suffix); }

using testing::readText;
using testing::ToolRun;

ToolRun runTool(const std::string& args) {
  return testing::runTool(SSL_DETECT_EXE, "ssl_detect_", args);
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

// The few fields the tests check, read from one output line (the format landmarksJson
// writes: `"key": value`, landmarks as flat objects).
struct Found {
  double x, y, score, radius_px;
  std::string role;
};

double numberAfter(const std::string& text, std::size_t from, const std::string& key) {
  const std::size_t at = text.find("\"" + key + "\": ", from);
  if (at == std::string::npos) return std::nan("");
  return std::stod(text.substr(at + key.size() + 4));
}

std::vector<Found> landmarksOf(const std::string& line) {
  std::vector<Found> out;
  const std::size_t list = line.find("\"landmarks\": [");
  if (list == std::string::npos) return out;
  for (std::size_t at = line.find('{', list); at != std::string::npos;
       at = line.find('{', at + 1)) {
    const std::size_t end = line.find('}', at);
    const std::string obj = line.substr(at, end - at);
    const std::size_t role = obj.find("\"role\": \"");
    out.push_back({numberAfter(obj, 0, "x"), numberAfter(obj, 0, "y"), numberAfter(obj, 0, "score"),
                   numberAfter(obj, 0, "radius_px"),
                   role == std::string::npos
                       ? ""
                       : obj.substr(role + 9, obj.find('"', role + 9) - role - 9)});
  }
  return out;
}

// A rendered frame of the default target, fronto-parallel at `range_m`, written as PGM.
std::string renderFrame(const std::string& suffix, double range_m = 1.2,
                        const render::PinholeIntrinsics& camera = {}) {
  const std::string path = tempPath(suffix);
  const Image<std::uint8_t> frame =
      render::renderTarget(TargetGeometry::defaultA3(), camera, render::poseFacingCamera(range_m));
  const Status st = io::writePgm(path, frame.view());
  EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error().message);
  return path;
}

TEST(SslDetectTool, FindsTheThreeLandmarksWhereTheyProject) {
  const std::string pgm = renderFrame(".pgm");
  const ToolRun r = runTool("'" + pgm + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<std::string> out = lines(r.out);
  ASSERT_EQ(out.size(), 1U) << r.out;
  EXPECT_EQ(out[0].rfind("{\"image\": \"" + pgm + "\", \"width\": 640, \"height\": 480, ", 0), 0U)
      << out[0];
  const std::vector<Found> found = landmarksOf(out[0]);
  ASSERT_EQ(found.size(), 3U) << out[0];
  for (std::size_t i = 1; i < found.size(); ++i) EXPECT_GE(found[i - 1].score, found[i].score);

  // Pinhole projection of each pattern centre: u = fx X / Z + cx, v = fy Y / Z + cy.
  const render::PinholeIntrinsics k;
  const Eigen::Isometry3d T = render::poseFacingCamera(1.2);
  const TargetGeometry t = TargetGeometry::defaultA3();
  std::vector<std::string> roles;
  for (const Pattern& pat : t.patterns) {
    const Eigen::Vector3d p = T * Eigen::Vector3d(pat.centre_m.x(), pat.centre_m.y(), 0.0);
    const double u = k.fx * p.x() / p.z() + k.cx;
    const double v = k.fy * p.y() / p.z() + k.cy;
    const auto nearest = std::min_element(found.begin(), found.end(), [&](auto& a, auto& b) {
      return std::hypot(a.x - u, a.y - v) < std::hypot(b.x - u, b.y - v);
    });
    EXPECT_LT(std::hypot(nearest->x - u, nearest->y - v), 1.5)
        << toString(pat.role) << " projects to " << u << ", " << v;
    EXPECT_EQ(nearest->role, toString(pat.role));
    EXPECT_NEAR(nearest->radius_px, k.fx * pat.radius_m / p.z(),
                0.15 * k.fx * pat.radius_m / p.z());
    roles.push_back(nearest->role);
  }
  std::sort(roles.begin(), roles.end());
  EXPECT_EQ(roles, (std::vector<std::string>{"large", "small", "small"}));
}

TEST(SslDetectTool, BadImageIsReportedAndTheOthersProcessed) {
  const std::string good = renderFrame(".pgm");
  const std::string bad = tempPath(".truncated.pgm");
  {
    const std::string bytes = readText(good);
    std::ofstream out(bad, std::ios::binary);
    out.write(bytes.data(), 5000);
  }
  const ToolRun r = runTool("'" + good + "' '" + bad + "' '" + good + "'");
  EXPECT_EQ(r.status, 1);
  const std::vector<std::string> out = lines(r.out);
  ASSERT_EQ(out.size(), 2U) << r.out;
  for (const std::string& l : out) EXPECT_EQ(landmarksOf(l).size(), 3U) << l;
  const std::vector<std::string> err = lines(r.err);
  ASSERT_EQ(err.size(), 1U) << r.err;
  EXPECT_NE(err[0].find(bad), std::string::npos) << err[0];
  EXPECT_NE(err[0].find("truncated"), std::string::npos) << err[0];

  const ToolRun missing = runTool("/nonexistent/x.pgm");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("/nonexistent/x.pgm"), std::string::npos) << missing.err;
  EXPECT_TRUE(missing.out.empty());
}

TEST(SslDetectTool, CameraCalibrationSizeIsChecked) {
  const std::string cam = SSL_SOURCE_DIR "/data/cameras/default-640x480.yaml";
  const std::string small = renderFrame(".320.pgm", 2.4, {320, 240, 250.0, 250.0, 159.5, 119.5});
  const std::string good = renderFrame(".640.pgm");
  const ToolRun r = runTool("--camera '" + cam + "' '" + small + "' '" + good + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(lines(r.out).size(), 1U) << r.out;
  EXPECT_NE(r.out.find(good), std::string::npos);
  EXPECT_NE(
      r.err.find(small + ": 320x240 does not match the camera calibration " + cam + " (640x480)"),
      std::string::npos)
      << r.err;

  const std::string bad_cam = tempPath(".yaml");
  {
    std::ofstream y(bad_cam);
    y << "image_width: 640\n";
  }
  const ToolRun b = runTool("--camera '" + bad_cam + "' '" + good + "'");
  EXPECT_EQ(b.status, 1);
  EXPECT_NE(b.err.find(bad_cam + ":1: image_height: missing required field"), std::string::npos)
      << b.err;
}

// --camera adds the pose: the first candidate's t is the rendered target's position and its
// q the rendered rotation (within what one frame fixes: 2% of range, 3 degrees at 30 deg tilt).
TEST(SslDetectTool, CameraGivesThePose) {
  const std::string cam = SSL_SOURCE_DIR "/data/cameras/default-640x480.yaml";
  const Eigen::Isometry3d pose = render::poseFacingCamera(1.8, 0.5, 0.52, 0.1, -0.05);
  const std::string path = tempPath(".pose.pgm");
  ASSERT_TRUE(
      io::writePgm(path, render::renderTarget(TargetGeometry::defaultA3(), {}, pose).view()));
  const ToolRun r = runTool("--camera '" + cam + "' '" + path + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::size_t at = r.out.find("\"pose\": {\"case\": 3");
  ASSERT_NE(at, std::string::npos) << r.out;
  EXPECT_NEAR(numberAfter(r.out, at, "range_m"), pose.translation().norm(),
              0.02 * pose.translation().norm());
  const std::size_t t_at = r.out.find("\"t\": [", at);
  ASSERT_NE(t_at, std::string::npos);
  std::istringstream t_text(r.out.substr(t_at + 6));
  Eigen::Vector3d t;
  char sep = 0;
  t_text >> t.x() >> sep >> t.y() >> sep >> t.z();
  EXPECT_LT((t - pose.translation()).norm(), 0.02 * pose.translation().norm()) << r.out;
  const std::size_t q_at = r.out.find("\"q\": [", at);
  std::istringstream q_text(r.out.substr(q_at + 6));
  Eigen::Quaterniond q;
  q_text >> q.w() >> sep >> q.x() >> sep >> q.y() >> sep >> q.z();
  EXPECT_LT(q.angularDistance(Eigen::Quaterniond(pose.linear())), 3.0 * M_PI / 180.0) << r.out;

  // Without a calibration there is no pose field.
  const ToolRun plain = runTool("'" + path + "'");
  EXPECT_EQ(plain.out.find("\"pose\""), std::string::npos);
}

TEST(SslDetectTool, DebugOutWritesBothImages) {
  const std::string pgm = renderFrame(".pgm");
  const std::filesystem::path dir = tempPath("_debug/nested");
  std::filesystem::remove_all(dir);
  const ToolRun r = runTool("--debug-out '" + dir.string() + "' '" + pgm + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string stem = std::filesystem::path(pgm).stem().string();
  const auto response = io::readImage((dir / (stem + ".response.pgm")).string());
  ASSERT_TRUE(response.ok()) << response.error().message;
  EXPECT_EQ(response->width(), 640);
  EXPECT_EQ(response->height(), 480);
  // The large pattern's centre scores high, the background nothing.
  const std::vector<Found> found = landmarksOf(lines(r.out).at(0));
  ASSERT_FALSE(found.empty());
  EXPECT_GT(response->at(static_cast<int>(std::lround(found[0].x)),
                         static_cast<int>(std::lround(found[0].y))),
            100);
  EXPECT_EQ(response->at(5, 5), 0);
  const auto overlay = io::readImage((dir / (stem + ".overlay.png")).string());
  ASSERT_TRUE(overlay.ok()) << overlay.error().message;
  EXPECT_EQ(overlay->width(), 640);
  EXPECT_EQ(overlay->height(), 480);
}

TEST(SslDetectTool, RoiRestrictsTheSearch) {
  const std::string pgm = renderFrame(".pgm");
  // Around the large pattern only (it projects to about (320, 196) at 1.2 m).
  const ToolRun r = runTool("--roi 270,146,100,100 '" + pgm + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::vector<Found> found = landmarksOf(r.out);
  ASSERT_EQ(found.size(), 1U) << r.out;
  EXPECT_NEAR(found[0].x, 319.5, 1.5);
}

TEST(SslDetectTool, SingleScaleAndWindowRun) {
  const std::string pgm = renderFrame(".pgm");
  ToolRun r = runTool("--single-scale '" + pgm + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<Found> found = landmarksOf(r.out);
  ASSERT_FALSE(found.empty()) << r.out;
  EXPECT_GT(found[0].score, 20.0);  // raw M, in grey levels
  r = runTool("--window 20 --threshold 0.3 '" + pgm + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(landmarksOf(r.out).size(), 3U) << r.out;
}

TEST(SslDetectTool, SampleIsADemo) {
  const std::string sample = tempPath(".sample.pgm");
  const ToolRun r = runTool("--sample '" + sample + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(std::filesystem::exists(sample));
  const std::vector<std::string> out = lines(r.out);
  ASSERT_EQ(out.size(), 1U);
  std::vector<std::string> roles;
  for (const Found& f : landmarksOf(out[0])) roles.push_back(f.role);
  std::sort(roles.begin(), roles.end());
  EXPECT_EQ(roles, (std::vector<std::string>{"large", "small", "small"})) << out[0];
}

TEST(SslDetectTool, FileNamesAreEscaped) {
  const std::string pgm = renderFrame(".pgm");
  const std::string odd = tempPath("_q\"b\\.pgm");
  std::filesystem::copy_file(pgm, odd, std::filesystem::copy_options::overwrite_existing);
  const ToolRun r = runTool("'" + odd + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("_q\\\"b\\\\.pgm\""), std::string::npos) << r.out;
}

TEST(SslDetectTool, UsageErrors) {
  struct Case {
    std::string args;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"--roi 1,2,3 a.pgm", "--roi '1,2,3'"},
      {"--bogus a.pgm", "unknown option '--bogus'"},
      {"--window 0 a.pgm", "--window '0'"},
      {"", "nothing to do"},
  };
  for (const Case& c : cases) {
    const ToolRun r = runTool(c.args);
    EXPECT_EQ(r.status, 2) << c.args;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  const ToolRun t = runTool("--target /nonexistent/t.yaml a.pgm");
  EXPECT_EQ(t.status, 1);
  EXPECT_NE(t.err.find("/nonexistent/t.yaml"), std::string::npos) << t.err;
}

TEST(SslDetectTool, HelpAndVersion) {
  ToolRun r = runTool("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("Usage: ssl-detect", 0), 0U) << r.out;
  for (const char* o : {"--camera", "--target", "--window", "--single-scale", "--threshold",
                        "--roi", "--debug-out", "--sample", "--version"}) {
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
  }
  r = runTool("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("ssl-detect ", 0), 0U) << r.out;
  EXPECT_GT(r.out.size(), std::string("ssl-detect \n").size());
}

}  // namespace
}  // namespace ssl::app
