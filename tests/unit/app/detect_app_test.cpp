// Tests of ssl-detect's library parts: option parsing, JSON output and the debug images.
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "ssl_detect/debug_overlay.hpp"
#include "ssl_detect/detect_options.hpp"
#include "ssl_detect/landmark_json.hpp"

namespace ssl::app {
namespace {

Result<DetectOptions> parse(const std::vector<std::string_view>& args) {
  return parseDetectOptions(args);
}

TEST(DetectOptions, DefaultsAreTheLibraryDefaults) {
  const auto opt = parse({"a.pgm"});
  ASSERT_TRUE(opt.ok()) << opt.error().message;
  EXPECT_EQ(opt->images, std::vector<std::string>{"a.pgm"});
  EXPECT_TRUE(opt->rois.empty());
  const detect::DetectorConfig c = detectorConfig(*opt);
  const detect::DetectorConfig d{};
  EXPECT_FALSE(c.paper_mode);
  EXPECT_EQ(c.response.num_windows, d.response.num_windows);
  EXPECT_EQ(c.response.windows, d.response.windows);
  EXPECT_EQ(c.threshold, d.threshold);
}

TEST(DetectOptions, EveryOption) {
  const auto opt = parse({"--camera", "cam.yaml", "a.pgm", "--target", "t.yaml", "--roi",
                          "1,2,30,40", "--roi", "0,0,5,6", "--debug-out", "dbg", "--sample",
                          "s.pgm", "--threshold", "0.4", "--window", "20", "--", "-b.png"});
  ASSERT_TRUE(opt.ok()) << opt.error().message;
  EXPECT_EQ(*opt->camera_file, "cam.yaml");
  EXPECT_EQ(*opt->target_file, "t.yaml");
  EXPECT_EQ(*opt->debug_dir, "dbg");
  EXPECT_EQ(*opt->sample_path, "s.pgm");
  ASSERT_EQ(opt->rois.size(), 2U);
  EXPECT_EQ(opt->rois[0], (Rect{1, 2, 30, 40}));
  EXPECT_EQ(opt->rois[1], (Rect{0, 0, 5, 6}));
  EXPECT_EQ(opt->images, (std::vector<std::string>{"a.pgm", "-b.png"}));
  const detect::DetectorConfig c = detectorConfig(*opt);
  EXPECT_FALSE(c.paper_mode);
  EXPECT_EQ(c.response.num_windows, 1);
  EXPECT_EQ(c.response.windows[0], 20);
  EXPECT_FLOAT_EQ(c.threshold, 0.4F);
}

TEST(DetectOptions, SingleScaleIsThePaperDetector) {
  auto opt = parse({"--single-scale", "a.pgm"});
  ASSERT_TRUE(opt.ok()) << opt.error().message;
  detect::DetectorConfig c = detectorConfig(*opt);
  EXPECT_TRUE(c.paper_mode);
  EXPECT_EQ(c.paper.window, 40);
  EXPECT_EQ(c.paper_threshold, detect::DetectorConfig{}.paper_threshold);

  opt = parse({"--single-scale", "--window", "25", "--threshold", "35", "a.pgm"});
  ASSERT_TRUE(opt.ok()) << opt.error().message;
  c = detectorConfig(*opt);
  EXPECT_TRUE(c.paper_mode);
  EXPECT_EQ(c.paper.window, 25);
  EXPECT_FLOAT_EQ(c.paper_threshold, 35.0F);
  EXPECT_EQ(c.threshold, detect::DetectorConfig{}.threshold);  // the other mode's is untouched
}

TEST(DetectOptions, HelpAndVersionNeedNoImage) {
  auto opt = parse({"--help"});
  ASSERT_TRUE(opt.ok());
  EXPECT_TRUE(opt->help);
  opt = parse({"--version"});
  ASSERT_TRUE(opt.ok());
  EXPECT_TRUE(opt->version);
  opt = parse({"--sample", "s.pgm"});
  ASSERT_TRUE(opt.ok());
  EXPECT_TRUE(opt->images.empty());
}

TEST(DetectOptions, BadArgumentsNameTheArgument) {
  struct Case {
    std::vector<std::string_view> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"--roi", "1,2,3", "a.pgm"}, "--roi '1,2,3'"},
      {{"--roi", "1,2,3,4,5", "a.pgm"}, "--roi '1,2,3,4,5'"},
      {{"--roi", "1,2,0,4", "a.pgm"}, "--roi '1,2,0,4'"},
      {{"--roi", "-1,2,3,4", "a.pgm"}, "--roi '-1,2,3,4'"},
      {{"--roi", "1,2,3,x", "a.pgm"}, "--roi '1,2,3,x'"},
      {{"--roi", "1,,3,4", "a.pgm"}, "--roi '1,,3,4'"},
      {{"--roi", " 1,2,3,4", "a.pgm"}, "--roi ' 1,2,3,4'"},
      {{"--bogus", "a.pgm"}, "unknown option '--bogus'"},
      {{"--window", "0", "a.pgm"}, "--window '0'"},
      {{"--window", "48", "a.pgm"}, "--window '48'"},
      {{"--window", "2x", "a.pgm"}, "--window '2x'"},
      {{"--threshold", "-1", "a.pgm"}, "--threshold '-1'"},
      {{"--threshold", "nan", "a.pgm"}, "--threshold 'nan'"},
      {{"--threshold", "", "a.pgm"}, "--threshold ''"},
      {{"a.pgm", "--camera"}, "--camera needs a value"},
      {{"--target", "a.yaml", "--target", "b.yaml", "a.pgm"}, "--target given twice"},
      {{}, "nothing to do"},
      {{"--window", "20"}, "nothing to do"},
  };
  for (const Case& c : cases) {
    const auto opt = parse(c.args);
    ASSERT_FALSE(opt.ok()) << c.message;
    EXPECT_NE(opt.error().message.find(c.message), std::string::npos)
        << "expected '" << c.message << "' in '" << opt.error().message << "'";
  }
}

TEST(DetectOptions, UsageDocumentsEveryOption) {
  const std::string usage = detectUsage();
  for (const char* o : {"--camera", "--target", "--window", "--single-scale", "--threshold",
                        "--roi", "--debug-out", "--sample", "--help", "--version"}) {
    EXPECT_NE(usage.find(std::string("  ") + o), std::string::npos) << o;
  }
  EXPECT_NE(usage.find("\"pose\": {\"case\""), std::string::npos);
}

TEST(LandmarkJson, EscapesStrings) {
  EXPECT_EQ(jsonString(""), "\"\"");
  EXPECT_EQ(jsonString("a.pgm"), "\"a.pgm\"");
  EXPECT_EQ(jsonString("say \"hi\""), "\"say \\\"hi\\\"\"");
  EXPECT_EQ(jsonString("C:\\img\\a.pgm"), "\"C:\\\\img\\\\a.pgm\"");
  EXPECT_EQ(jsonString("a\nb\tc\rd\be\ff"), "\"a\\nb\\tc\\rd\\be\\ff\"");
  EXPECT_EQ(jsonString(std::string_view("\x01\x1f\x7f", 3)), "\"\\u0001\\u001f\x7f\"");
  EXPECT_EQ(jsonString(std::string_view("a\0b", 3)), "\"a\\u0000b\"");
  EXPECT_EQ(jsonString("/"), "\"/\"");
  // Valid UTF-8 passes through; invalid bytes become U+FFFD.
  EXPECT_EQ(jsonString("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x9f"),
            "\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x90\x9f\"");
  EXPECT_EQ(jsonString("a\xff"
                       "b"),
            "\"a\\ufffdb\"");
  EXPECT_EQ(jsonString("\xc3"), "\"\\ufffd\"");                        // truncated sequence
  EXPECT_EQ(jsonString("\xc0\xaf"), "\"\\ufffd\\ufffd\"");             // overlong '/'
  EXPECT_EQ(jsonString("\xed\xa0\x80"), "\"\\ufffd\\ufffd\\ufffd\"");  // surrogate
}

TEST(LandmarkJson, Numbers) {
  EXPECT_EQ(jsonNumber(1.23456, 3), "1.235");
  EXPECT_EQ(jsonNumber(-2.0, 4), "-2.0000");
  EXPECT_EQ(jsonNumber(-0.0001, 3), "0.000");
  EXPECT_EQ(jsonNumber(std::nan(""), 3), "null");
  EXPECT_EQ(jsonNumber(1.0 / 0.0, 3), "null");
  EXPECT_EQ(jsonNumber(1e300, 3).find('e') != std::string::npos, true);
}

TEST(LandmarkJson, LineFormat) {
  LandmarkList list;
  EXPECT_EQ(landmarksJson("x\"y.pgm", 640, 480, list),
            "{\"image\": \"x\\\"y.pgm\", \"width\": 640, \"height\": 480, \"landmarks\": []}");
  Landmark a;
  a.x = 10.5F;
  a.y = 20.25F;
  a.score = 0.875F;
  a.radius_px = 30.0F;
  a.profile_fit = 0.9F;
  a.window = 28;
  a.role = LandmarkRole::kLarge;
  Landmark b = a;
  b.role = LandmarkRole::kUnknown;
  b.window = 7;
  list.push(a);
  list.push(b);
  const std::string line = landmarksJson("a.pgm", 64, 48, list);
  EXPECT_EQ(line,
            "{\"image\": \"a.pgm\", \"width\": 64, \"height\": 48, \"landmarks\": ["
            "{\"x\": 10.500, \"y\": 20.250, \"score\": 0.8750, \"radius_px\": 30.000, "
            "\"profile_fit\": 0.9000, \"window\": 28, \"role\": \"large\"}, "
            "{\"x\": 10.500, \"y\": 20.250, \"score\": 0.8750, \"radius_px\": 30.000, "
            "\"profile_fit\": 0.9000, \"window\": 7, \"role\": \"unknown\"}]}");
  EXPECT_EQ(line.find('\n'), std::string::npos);
}

TEST(LandmarkJson, PoseWithCirclePoses) {
  geometry::PoseEstimate pose;
  pose.landmark_case = 1;
  pose.bearing_cam = Eigen::Vector3d::UnitZ();
  pose.range_m = 2.0;
  pose.range_sigma_m = 0.1;
  pose.circle.count = 2;
  pose.circle.solutions[0] = {Eigen::Vector3d(0.0, 0.0, 2.0), Eigen::Vector3d(0.0, 0.6, 0.8)};
  pose.circle.solutions[1] = {Eigen::Vector3d(0.0, 0.0, 2.0), Eigen::Vector3d(0.0, -0.6, 0.8)};
  const std::string json = poseJson(pose);
  EXPECT_EQ(json,
            "{\"case\": 1, \"bearing\": [0.000000, 0.000000, 1.000000], \"range_m\": 2.0000, "
            "\"range_sigma_m\": 0.1000, \"circle\": {\"pattern\": \"large\", \"solutions\": "
            "[{\"centre\": [0.0000, 0.0000, 2.0000], \"normal\": [0.00000, 0.60000, 0.80000]}, "
            "{\"centre\": [0.0000, 0.0000, 2.0000], \"normal\": [0.00000, -0.60000, 0.80000]}]}}");
  // Case 2 with candidates lists them, as case 3 does.
  geometry::PoseEstimate two;
  two.landmark_case = 2;
  two.bearing_cam = Eigen::Vector3d::UnitZ();
  two.range_m = 2.0;
  two.num_candidates = 1;
  two.candidates[0].t_cam_target = Eigen::Vector3d(0.0, 0.0, 2.0);
  EXPECT_NE(poseJson(two).find("\"candidates\": [{\"q\""), std::string::npos) << poseJson(two);
}

TEST(DebugOverlay, ResponseScaling) {
  Image<float> r(4, 2, 0.0F);
  r.at(0, 0) = 1.0F;
  r.at(1, 0) = 0.5F;
  r.at(2, 0) = -0.3F;
  r.at(3, 0) = 2.0F;
  r.at(0, 1) = std::nanf("");
  Image<std::uint8_t> g = responseToGrey(r.view(), false, {});
  EXPECT_EQ(g.at(0, 0), 255);
  EXPECT_EQ(g.at(1, 0), 128);
  EXPECT_EQ(g.at(2, 0), 0);
  EXPECT_EQ(g.at(3, 0), 255);
  EXPECT_EQ(g.at(0, 1), 0);
  // Paper mode: scaled by the maximum.
  g = responseToGrey(r.view(), true, {});
  EXPECT_EQ(g.at(3, 0), 255);
  EXPECT_EQ(g.at(0, 0), 128);
  // Outside the ROIs: 0, and the maximum is taken inside them only.
  const std::vector<Rect> rois = {{0, 0, 2, 1}};
  g = responseToGrey(r.view(), true, rois);
  EXPECT_EQ(g.at(0, 0), 255);
  EXPECT_EQ(g.at(1, 0), 128);
  EXPECT_EQ(g.at(3, 0), 0);
}

TEST(DebugOverlay, MarksColouredByRole) {
  Image<std::uint8_t> grey(100, 60, 100);
  LandmarkList list;
  Landmark l;
  l.x = 30.0F;
  l.y = 30.0F;
  l.radius_px = 20.0F;
  l.role = LandmarkRole::kLarge;
  list.push(l);
  l.x = 80.0F;
  l.radius_px = 10.0F;
  l.role = LandmarkRole::kSmall;
  list.push(l);
  l.x = 95.0F;  // circle partly off the image: clipped
  l.y = 5.0F;
  l.radius_px = 0.0F;  // not measured: cross only
  l.role = LandmarkRole::kUnknown;
  list.push(l);
  const std::vector<std::uint8_t> rgb = drawOverlay(grey.view(), list);
  ASSERT_EQ(rgb.size(), 100U * 60U * 3U);
  const auto px = [&](int x, int y) {
    const std::size_t i = (static_cast<std::size_t>(y) * 100 + static_cast<std::size_t>(x)) * 3;
    return std::array<int, 3>{rgb[i], rgb[i + 1], rgb[i + 2]};
  };
  EXPECT_EQ(px(30, 30), (std::array<int, 3>{255, 0, 0}));  // cross centre
  EXPECT_EQ(px(50, 30), (std::array<int, 3>{255, 0, 0}));  // on the circle
  EXPECT_EQ(px(30, 10), (std::array<int, 3>{255, 0, 0}));
  EXPECT_EQ(px(40, 40), (std::array<int, 3>{100, 100, 100}));  // inside, off the marks
  EXPECT_EQ(px(80, 30), (std::array<int, 3>{0, 255, 0}));
  EXPECT_EQ(px(90, 30), (std::array<int, 3>{0, 255, 0}));
  EXPECT_EQ(px(95, 5), (std::array<int, 3>{255, 255, 0}));
  EXPECT_EQ(px(2, 58), (std::array<int, 3>{100, 100, 100}));
}

}  // namespace
}  // namespace ssl::app
