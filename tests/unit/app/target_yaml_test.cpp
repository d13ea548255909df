// Tests of the target YAML loader: shipped files, and every way a file can be wrong.
#include "config/target_yaml.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace ssl::config {
namespace {

void expectSameTarget(const TargetGeometry& a, const TargetGeometry& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_DOUBLE_EQ(a.p, b.p);
  EXPECT_NEAR(a.sheet.width_m, b.sheet.width_m, 1e-12);
  EXPECT_NEAR(a.sheet.height_m, b.sheet.height_m, 1e-12);
  EXPECT_TRUE(a.sheet.centre_m.isApprox(b.sheet.centre_m, 1e-12))
      << a.sheet.centre_m.transpose() << " vs " << b.sheet.centre_m.transpose();
  ASSERT_EQ(a.patterns.size(), b.patterns.size());
  for (std::size_t i = 0; i < a.patterns.size(); ++i) {
    EXPECT_EQ(a.patterns[i].role, b.patterns[i].role) << i;
    EXPECT_NEAR(a.patterns[i].radius_m, b.patterns[i].radius_m, 1e-12) << i;
    EXPECT_NEAR((a.patterns[i].centre_m - b.patterns[i].centre_m).norm(), 0.0, 1e-12) << i;
  }
}

TEST(TargetYaml, ShippedFilesEqualTheBuiltInGeometries) {
  const auto a3 = loadTargetYaml(SSL_SOURCE_DIR "/data/targets/a3-default.yaml");
  ASSERT_TRUE(a3.ok()) << a3.error().message;
  expectSameTarget(*a3, TargetGeometry::defaultA3());
  const auto a1 = loadTargetYaml(SSL_SOURCE_DIR "/data/targets/a1-long-range.yaml");
  ASSERT_TRUE(a1.ok()) << a1.error().message;
  expectSameTarget(*a1, TargetGeometry::longRangeA1());
}

TEST(TargetYaml, MissingFileNamesIt) {
  const auto r = loadTargetYaml("/nonexistent/target.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("/nonexistent/target.yaml: ", 0), 0U) << r.error().message;
}

// Block style so that every field is on its own line (line numbers below refer to this).
const std::string kBase =
    "name: test\n"                        // 1
    "p: 0.5\n"                            // 2
    "sheet:\n"                            // 3
    "  width_m: 0.297\n"                  // 4
    "  height_m: 0.420\n"                 // 5
    "  centre_m: [0.0, -0.0509805]\n"     // 6
    "patterns:\n"                         // 7
    "  - role: large\n"                   // 8
    "    radius_m: 0.100\n"               // 9
    "    centre_m: [0.0, -0.103923]\n"    // 10
    "  - role: small\n"                   // 11
    "    radius_m: 0.050\n"               // 12
    "    centre_m: [-0.090, 0.051962]\n"  // 13
    "  - role: small\n"                   // 14
    "    radius_m: 0.050\n"               // 15
    "    centre_m: [0.090, 0.051962]\n";  // 16

// kBase with the first occurrence of `from` replaced by `to`.
std::string edited(const std::string& from, const std::string& to) {
  std::string s = kBase;
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

TEST(TargetYaml, BaseTextIsValid) {
  const auto t = parseTargetYaml(kBase, "t.yaml");
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(t->name, "test");
  TargetGeometry expected = TargetGeometry::defaultA3();
  expected.name = "test";
  expectSameTarget(*t, expected);
}

struct BadCase {
  const char* label;
  std::string text;
  int line;           // expected line in "t.yaml:LINE: "
  const char* field;  // the message names this field right after the line
  const char* also;   // and contains this
};

std::vector<BadCase> badCases() {
  return {
      {"p_too_big", edited("p: 0.5", "p: 1.5"), 2, "p", "must be in (0, 1)"},
      {"p_zero", edited("p: 0.5", "p: 0"), 2, "p", "must be in (0, 1)"},
      {"p_negative", edited("p: 0.5", "p: -0.5"), 2, "p", "must be in (0, 1)"},
      {"p_text", edited("p: 0.5", "p: abc"), 2, "p", "expected a finite number, got 'abc'"},
      {"p_nan", edited("p: 0.5", "p: .nan"), 2, "p", "finite"},
      {"p_list", edited("p: 0.5", "p: [0.5]"), 2, "p", "expected a finite number"},
      {"negative_radius", edited("radius_m: 0.050", "radius_m: -0.05"), 12, "patterns[1].radius_m",
       "must be > 0"},
      {"zero_radius", edited("radius_m: 0.100", "radius_m: 0"), 9, "patterns[0].radius_m",
       "must be > 0"},
      {"overlap", edited("centre_m: [0.090, 0.051962]", "centre_m: [-0.03, 0.051962]"), 14,
       "patterns[2]", "overlaps patterns[1]"},
      {"off_sheet", edited("centre_m: [0.0, -0.103923]", "centre_m: [0.0, -0.2]"), 8, "patterns[0]",
       "off the sheet"},
      {"unknown_top_key", kBase + "scale: 2\n", 17, "scale", "unknown key"},
      {"unknown_pattern_key",
       edited("    radius_m: 0.100\n", "    radius_m: 0.100\n    colour: red\n"), 10,
       "patterns[0].colour", "unknown key"},
      {"typo_sheet_key", edited("height_m", "heigth_m"), 5, "sheet.heigth_m", "unknown key"},
      {"missing_p", edited("p: 0.5\n", ""), 1, "p", "missing required field"},
      {"missing_sheet_width", edited("  width_m: 0.297\n", ""), 4, "sheet.width_m",
       "missing required field"},
      {"missing_radius", edited("    radius_m: 0.050\n", ""), 11, "patterns[1].radius_m",
       "missing required field"},
      {"missing_role", edited("  - role: large\n    radius_m", "  - radius_m"), 8,
       "patterns[0].role", "missing required field"},
      {"wrong_role", edited("role: small", "role: medium"), 11, "patterns[1].role",
       "must be 'large' or 'small', got 'medium'"},
      {"two_large", edited("role: small", "role: large"), 7, "patterns",
       "exactly one large and two small"},
      {"two_patterns",
       kBase.substr(0, kBase.find("  - role: small\n    radius_m: 0.050\n    centre_m: [0.090")), 7,
       "patterns", "exactly one large and two small"},
      {"centre_one_number", edited("centre_m: [0.0, -0.103923]", "centre_m: [1]"), 10,
       "patterns[0].centre_m", "expected a list of 2 numbers"},
      {"centre_scalar", edited("centre_m: [0.0, -0.103923]", "centre_m: 3"), 10,
       "patterns[0].centre_m", "expected a list of 2 numbers"},
      {"centre_text", edited("centre_m: [0.0, -0.103923]", "centre_m: [0.0, y]"), 10,
       "patterns[0].centre_m[1]", "expected a finite number, got 'y'"},
      {"sheet_width_text", edited("width_m: 0.297", "width_m: wide"), 4, "sheet.width_m",
       "expected a finite number"},
      {"sheet_negative", edited("width_m: 0.297", "width_m: -0.297"), 4, "sheet.width_m",
       "must be > 0"},
      {"sheet_scalar",
       edited("sheet:\n  width_m: 0.297\n  height_m: 0.420\n  centre_m: [0.0, -0.0509805]\n",
              "sheet: a3\n"),
       3, "sheet", "expected a map"},
      {"patterns_scalar", kBase.substr(0, kBase.find("patterns:")) + "patterns: 3\n", 7, "patterns",
       "expected a list"},
      {"pattern_scalar",
       edited("  - role: large\n    radius_m: 0.100\n    centre_m: [0.0, -0.103923]\n",
              "  - big\n"),
       8, "patterns[0]", "expected a map"},
      {"name_list", edited("name: test", "name: [a, b]"), 1, "name", "expected a string"},
  };
}

TEST(TargetYaml, BadFilesNameTheFieldAndLine) {
  for (const BadCase& bad : badCases()) {
    const auto t = parseTargetYaml(bad.text, "t.yaml");
    ASSERT_FALSE(t.ok()) << bad.label;
    const std::string& msg = t.error().message;
    const std::string prefix = "t.yaml:" + std::to_string(bad.line) + ": " + bad.field + ": ";
    EXPECT_EQ(msg.rfind(prefix, 0), 0U)
        << bad.label << ": got '" << msg << "', want prefix '" << prefix << "'";
    EXPECT_NE(msg.find(bad.also), std::string::npos) << bad.label << ": " << msg;
  }
}

TEST(TargetYaml, SyntaxErrorsAndOddDocuments) {
  auto t = parseTargetYaml("p: 0.5\nsheet: [0.297\npatterns: []\n", "s.yaml");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().message.rfind("s.yaml:", 0), 0U) << t.error().message;
  EXPECT_NE(t.error().message.find("syntax"), std::string::npos) << t.error().message;

  t = parseTargetYaml("", "e.yaml");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().message, "e.yaml:1: empty document");

  t = parseTargetYaml("- 1\n- 2\n", "l.yaml");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().message.rfind("l.yaml:1: expected a map", 0), 0U) << t.error().message;

  t = parseTargetYaml("p: 0.5\np: 0.6\n", "d.yaml");
  ASSERT_FALSE(t.ok());
  EXPECT_EQ(t.error().message.rfind("d.yaml:", 0), 0U) << t.error().message;
}

TEST(TargetYaml, FlowStyleAndOptionalName) {
  const auto t = parseTargetYaml(
      "p: 0.4\n"
      "sheet: {width_m: 0.297, height_m: 0.420, centre_m: [0.0, -0.0509805]}\n"
      "patterns:\n"
      "  - {role: large, radius_m: 0.100, centre_m: [0.0, -0.103923]}\n"
      "  - {role: small, radius_m: 0.050, centre_m: [-0.090, 0.051962]}\n"
      "  - {role: small, radius_m: 0.050, centre_m: [0.090, 0.051962]}\n",
      "f.yaml");
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_DOUBLE_EQ(t->p, 0.4);
  EXPECT_EQ(t->name, "");
  EXPECT_EQ(t->patterns[0].role, PatternRole::kLarge);
  EXPECT_EQ(t->patterns[2].role, PatternRole::kSmall);
  EXPECT_DOUBLE_EQ(t->patterns[2].centre_m.x(), 0.090);
}

}  // namespace
}  // namespace ssl::config
