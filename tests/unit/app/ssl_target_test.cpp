// Tests of ssl-target: the SVG writer (parsed back) and the built binary's outputs and errors.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "io/image_io.hpp"
#include "ssl_target/target_svg.hpp"
#include "target/target.hpp"
#include "tool_run.hpp"

namespace ssl::app {
namespace {

struct Circle {
  double cx, cy, r;
  std::string fill;
};

// Attributes of every `<tag ...>` element in `svg` (a minimal parser for what we write:
// name="value" pairs; std::regex trips a GCC 12 false positive under ASan).
using Attributes = std::map<std::string, std::string>;
std::vector<Attributes> elements(const std::string& svg, const std::string& tag) {
  std::vector<Attributes> out;
  const std::string open = "<" + tag + " ";
  for (std::size_t at = svg.find(open); at != std::string::npos; at = svg.find(open, at + 1)) {
    const std::size_t end = svg.find('>', at);
    Attributes attrs;
    std::size_t pos = at + open.size();
    while (pos < end) {
      const std::size_t eq = svg.find("=\"", pos);
      if (eq == std::string::npos || eq > end) break;
      const std::size_t close = svg.find('"', eq + 2);
      std::string name = svg.substr(pos, eq - pos);
      name.erase(0, name.find_first_not_of(' '));
      attrs[name] = svg.substr(eq + 2, close - eq - 2);
      pos = close + 1;
    }
    out.push_back(attrs);
  }
  return out;
}

double num(const Attributes& a, const std::string& name) {
  const auto it = a.find(name);
  EXPECT_NE(it, a.end()) << name;
  return it == a.end() ? std::nan("") : std::stod(it->second);
}

std::vector<Circle> circles(const std::string& svg) {
  std::vector<Circle> out;
  for (const Attributes& a : elements(svg, "circle")) {
    out.push_back({num(a, "cx"), num(a, "cy"), num(a, "r"), a.count("fill") ? a.at("fill") : ""});
  }
  return out;
}

std::string svgOf(const TargetGeometry& t) {
  std::ostringstream s;
  const Status st = writeTargetSvg(t, s);
  EXPECT_TRUE(st.ok()) << (st.ok() ? "" : st.error().message);
  return s.str();
}

// Pattern centre in SVG coordinates: mm from the sheet's top-left corner.
Eigen::Vector2d toSheetMm(const TargetGeometry& t, const Eigen::Vector2d& p_m) {
  const Eigen::Vector2d corner =
      t.sheet.centre_m - 0.5 * Eigen::Vector2d(t.sheet.width_m, t.sheet.height_m);
  return (p_m - corner) * 1000.0;
}

class TargetSvg : public ::testing::TestWithParam<int> {
 protected:
  TargetGeometry target() const {
    return GetParam() == 0 ? TargetGeometry::defaultA3() : TargetGeometry::longRangeA1();
  }
};

TEST_P(TargetSvg, SheetSizeInMillimetres) {
  const TargetGeometry t = target();
  const std::string svg = svgOf(t);
  const std::string w = std::to_string(std::lround(t.sheet.width_m * 1000.0));
  const std::string h = std::to_string(std::lround(t.sheet.height_m * 1000.0));
  EXPECT_NE(
      svg.find("width=\"" + w + "mm\" height=\"" + h + "mm\" viewBox=\"0 0 " + w + " " + h + "\""),
      std::string::npos)
      << svg.substr(0, 300);
  EXPECT_NE(
      svg.find("<rect x=\"0\" y=\"0\" width=\"" + w + "\" height=\"" + h + "\" fill=\"white\"/>"),
      std::string::npos);
}

TEST_P(TargetSvg, CirclesMatchTheGeometry) {
  const TargetGeometry t = target();
  const std::vector<Circle> all = circles(svgOf(t));
  const double q = std::sqrt(t.p);
  std::size_t matched = 0;
  for (const Pattern& pat : t.patterns) {
    const Eigen::Vector2d c = toSheetMm(t, pat.centre_m);
    std::vector<Circle> mine;
    for (const Circle& k : all) {
      if (std::abs(k.cx - c.x()) < 1e-3 && std::abs(k.cy - c.y()) < 1e-3) mine.push_back(k);
    }
    const double r_mm = pat.radius_m * 1000.0;
    // Radii R q^k >= 0.2 mm: k = 0 .. floor(log(R / 0.2) / log(1 / q)).
    const auto expected_count =
        static_cast<std::size_t>(std::floor(std::log(r_mm / 0.2) / std::log(1.0 / q))) + 1;
    ASSERT_EQ(mine.size(), expected_count) << toString(pat.role) << " at " << c.transpose();
    for (std::size_t k = 0; k < mine.size(); ++k) {
      // Drawn from the outside in (later circles paint over earlier ones).
      EXPECT_NEAR(mine[k].r, r_mm * std::pow(q, static_cast<double>(k)), 2e-4) << k;
      EXPECT_EQ(mine[k].fill, k % 2 == 0 ? "black" : "white") << k;
    }
    EXPECT_GE(mine.back().r, 0.2);
    EXPECT_LT(mine.back().r * q, 0.2);
    matched += mine.size();
  }
  EXPECT_EQ(matched, all.size());  // no stray circles
}

TEST_P(TargetSvg, ScaleBarAndLegendOutsideThePatterns) {
  const TargetGeometry t = target();
  const std::string svg = svgOf(t);
  EXPECT_NE(svg.find("100 mm \u2014 check with a ruler"), std::string::npos);
  EXPECT_NE(svg.find("id=\"scale-bar\""), std::string::npos);
  // The bar is 100 mm long with 11 ticks 10 mm apart.
  std::vector<Attributes> bars;
  std::vector<double> ticks;
  for (const Attributes& a : elements(svg, "line")) {
    if (a.count("class") != 0 && a.at("class") == "tick") {
      ticks.push_back(num(a, "x1"));
      EXPECT_EQ(num(a, "x1"), num(a, "x2"));
    } else {
      bars.push_back(a);
    }
  }
  ASSERT_EQ(bars.size(), 1U);
  const Attributes& bar = bars[0];
  EXPECT_NEAR(num(bar, "x2") - num(bar, "x1"), 100.0, 1e-9);
  EXPECT_EQ(num(bar, "y1"), num(bar, "y2"));
  ASSERT_EQ(ticks.size(), 11U);
  for (std::size_t i = 1; i < ticks.size(); ++i) EXPECT_NEAR(ticks[i] - ticks[i - 1], 10.0, 1e-9);
  EXPECT_NEAR(ticks.front(), num(bar, "x1"), 1e-9);

  // Geometry as text.
  std::ostringstream head;
  head << "p = " << t.p;
  EXPECT_NE(svg.find(head.str()), std::string::npos);
  EXPECT_NE(svg.find(t.name), std::string::npos);
  for (const Pattern& pat : t.patterns) {
    std::ostringstream r;
    r << toString(pat.role) << ", R " << std::fixed;
    r.precision(1);
    r << pat.radius_m * 1000.0 << " mm";
    EXPECT_NE(svg.find(r.str()), std::string::npos) << r.str();
  }

  // Every text line (3.5 mm font: ascent above the baseline, ~1 mm descent) and the scale
  // bar stay at least 5 mm clear of every pattern, and on the sheet.
  int n_text = 0;
  const double bar_y = num(bar, "y1");
  std::vector<std::pair<double, double>> bands = {{bar_y - 5.0, bar_y}};
  for (const Attributes& a : elements(svg, "text")) {
    const double y = num(a, "y");
    bands.emplace_back(y - 3.5, y + 1.0);
    ++n_text;
  }
  EXPECT_GE(n_text, 2 + static_cast<int>(t.patterns.size()));
  for (const auto& [top, bottom] : bands) {
    EXPECT_GT(top, 0.0);
    EXPECT_LT(bottom, t.sheet.height_m * 1000.0);
    for (const Pattern& pat : t.patterns) {
      const double cy = toSheetMm(t, pat.centre_m).y();
      const double r = pat.radius_m * 1000.0;
      EXPECT_TRUE(bottom < cy - r - 5.0 || top > cy + r + 5.0)
          << "legend band [" << top << ", " << bottom << "] near pattern at y " << cy;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Layouts, TargetSvg, ::testing::Values(0, 1));

TEST(TargetSvgErrors, NoRoomOrInvalidTargetIsAnError) {
  TargetGeometry t = TargetGeometry::defaultA3();
  t.sheet.height_m = 0.31;  // patterns span 0.306 m: no margin for the legend
  t.sheet.centre_m.y() = -0.0509805;
  std::ostringstream s;
  Status st = writeTargetSvg(t, s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("no room"), std::string::npos) << st.error().message;
  EXPECT_TRUE(s.str().empty());

  t = TargetGeometry::defaultA3();
  t.p = 1.5;
  st = writeTargetSvg(t, s);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("p: must be in (0, 1)"), std::string::npos);
}

// ---- The binary ----

std::string tempPath(const std::string& suffix) { return testing::tempPath("ssl_target_", suffix); }

using testing::readText;
using testing::ToolRun;

ToolRun runTool(const std::string& args) {
  return testing::runTool(SSL_TARGET_EXE, "ssl_target_", args);
}

TEST(SslTargetTool, PgmHasSheetSizeAndDarkOuterRing) {
  const std::string pgm = tempPath(".pgm");
  const ToolRun r = runTool("--layout a3 --px-per-mm 1 --pgm '" + pgm + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto img = io::readImage(pgm);
  ASSERT_TRUE(img.ok()) << img.error().message;
  ASSERT_EQ(img->width(), 297);
  ASSERT_EQ(img->height(), 420);
  const TargetGeometry t = TargetGeometry::defaultA3();
  const Pattern& large = *t.largePattern();
  const Eigen::Vector2d c = toSheetMm(t, large.centre_m);  // 1 px per mm
  const double r_mm = large.radius_m * 1000.0;
  for (int k = 0; k < 12; ++k) {
    const double a = k * 2.0 * std::numbers::pi / 12.0;
    const auto at = [&](double frac) {
      const double x = c.x() + frac * r_mm * std::cos(a) - 0.5;
      const double y = c.y() + frac * r_mm * std::sin(a) - 0.5;
      return img->at(static_cast<int>(std::lround(x)), static_cast<int>(std::lround(y)));
    };
    EXPECT_LT(at(0.85), 30) << k;  // outer band: ink
    EXPECT_GT(at(0.6), 225) << k;  // next band: paper
    EXPECT_GT(at(1.1), 225) << k;  // around the pattern: paper
  }
}

TEST(SslTargetTool, PngAndSvgOutputs) {
  const std::string png = tempPath(".png");
  const std::string svg = tempPath(".svg");
  const ToolRun r = runTool("--layout a1 --png '" + png + "' --svg '" + svg + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto img = io::readImage(png);
  ASSERT_TRUE(img.ok()) << img.error().message;
  EXPECT_EQ(img->width(), 1188);
  EXPECT_EQ(img->height(), 1682);
  const std::string text = readText(svg);
  EXPECT_NE(text.find("width=\"594mm\" height=\"841mm\""), std::string::npos);
}

TEST(SslTargetTool, TargetFileIsUsed) {
  const std::string yaml = tempPath(".yaml");
  {
    std::ofstream out(yaml);
    out << "name: custom\np: 0.4\n"
           "sheet: {width_m: 0.297, height_m: 0.420, centre_m: [0.0, -0.0509805]}\n"
           "patterns:\n"
           "  - {role: large, radius_m: 0.100, centre_m: [0.0, -0.103923]}\n"
           "  - {role: small, radius_m: 0.050, centre_m: [-0.090, 0.051962]}\n"
           "  - {role: small, radius_m: 0.050, centre_m: [0.090, 0.051962]}\n";
  }
  const std::string svg = tempPath(".svg");
  const ToolRun r = runTool("--target '" + yaml + "' --svg '" + svg + "'");
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string text = readText(svg);
  EXPECT_NE(text.find("target custom, p = 0.4"), std::string::npos);
}

TEST(SslTargetTool, BadArgumentsFailWithAMessage) {
  const std::string out = tempPath(".svg");
  struct Case {
    std::string args;
    int status;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"--layout a5 --svg '" + out + "'", 2, "a5"},
      {"--bogus", 2, "unknown option '--bogus'"},
      {"stray.svg", 2, "unexpected argument 'stray.svg'"},
      {"--svg a.svg --svg b.svg", 2, "--svg given twice"},
      {"--svg", 2, "--svg needs a value"},
      {"--px-per-mm abc --pgm '" + out + "'", 2, "--px-per-mm"},
      {"--px-per-mm -1 --pgm '" + out + "'", 2, "--px-per-mm"},
      {"--px-per-mm 100 --pgm '" + out + "'", 1, "larger than"},
      {"--layout a3", 2, "nothing to do"},
      {"--layout a3 --target x.yaml --svg '" + out + "'", 2, "not both"},
      {"--target /nonexistent/t.yaml --svg '" + out + "'", 1, "/nonexistent/t.yaml"},
      {"--layout a3 --svg /nonexistent-dir/x.svg", 1, "/nonexistent-dir/x.svg"},
  };
  for (const Case& c : cases) {
    const ToolRun r = runTool(c.args);
    EXPECT_EQ(r.status, c.status) << c.args << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
  }
  const std::string yaml = tempPath(".yaml");
  {
    std::ofstream y(yaml);
    y << "p: 2\n";
  }
  const ToolRun r = runTool("--target '" + yaml + "' --svg '" + out + "'");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(yaml + ":1: "), std::string::npos) << r.err;
}

TEST(SslTargetTool, HelpAndVersion) {
  ToolRun r = runTool("--help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("Usage: ssl-target"), std::string::npos);
  r = runTool("--version");
  EXPECT_EQ(r.status, 0);
  EXPECT_EQ(r.out.rfind("ssl-target ", 0), 0U) << r.out;
  EXPECT_GT(r.out.size(), std::string("ssl-target \n").size());
}

}  // namespace
}  // namespace ssl::app
