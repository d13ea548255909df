// Camera extrinsics YAML: frames of the nominal mount, mounting angles, and malformed files.
#include "config/extrinsics_yaml.hpp"

#include <gtest/gtest.h>

#include <string>

namespace ssl::config {
namespace {

TEST(ExtrinsicsYaml, NominalMountLooksAlongTheVehicleX) {
  const auto T = parseExtrinsicsYaml("translation_m: [0.3, 0.0, 0.05]\n", "ext.yaml");
  ASSERT_TRUE(T) << T.error().message;
  // The optical axis (camera z) is the vehicle's x, image right its y, image down its z.
  EXPECT_LT((T->linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  EXPECT_LT((T->linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_LT((T->linear() * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  // A point 2 m ahead of the camera is 2.3 m ahead of the vehicle origin.
  const Eigen::Vector3d p = *T * Eigen::Vector3d(0.0, 0.0, 2.0);
  EXPECT_LT((p - Eigen::Vector3d(2.3, 0.0, 0.05)).norm(), 1e-12);
}

TEST(ExtrinsicsYaml, PitchDownTiltsTheOpticalAxisDown) {
  const auto T = parseExtrinsicsYaml(
      "translation_m: [0, 0, 0]\nmount_rpy_deg: [0, -30, 0]  # looking 30 deg down\n", "e.yaml");
  ASSERT_TRUE(T) << T.error().message;
  const Eigen::Vector3d axis = T->linear() * Eigen::Vector3d::UnitZ();
  // Down is +z in the vehicle frame.
  EXPECT_NEAR(axis.x(), std::cos(30.0 * M_PI / 180.0), 1e-12);
  EXPECT_NEAR(axis.z(), std::sin(30.0 * M_PI / 180.0), 1e-12);
  EXPECT_NEAR(axis.y(), 0.0, 1e-12);
}

TEST(ExtrinsicsYaml, YawRightTurnsTheCameraToStarboard) {
  const auto T =
      parseExtrinsicsYaml("translation_m: [0, 0, 0]\nmount_rpy_deg: [0, 0, 90]\n", "e.yaml");
  ASSERT_TRUE(T) << T.error().message;
  EXPECT_LT((T->linear() * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
}

TEST(ExtrinsicsYaml, MalformedFilesNameLineAndField) {
  struct Case {
    std::string text;
    std::string message;
  };
  const Case cases[] = {
      {"mount_rpy_deg: [0, 0, 0]\n", "e.yaml:1: translation_m: missing required field"},
      {"translation_m: [0, 0]\n",
       "e.yaml:1: translation_m: expected a list of 3 numbers, got a list"},
      {"translation_m: [0, x, 0]\n",
       "e.yaml:1: translation_m[1]: expected a finite number, got 'x'"},
      {"translation_m: [0, 0, 0]\nmount_rpy: [0, 0, 0]\n",
       "e.yaml:2: mount_rpy: unknown key (expected one of: translation_m, mount_rpy_deg)"},
      {"translation_m: [0, 0, 0]\nmount_rpy_deg: [0, 0, .nan]\n",
       "e.yaml:2: mount_rpy_deg[2]: expected a finite number, got '.nan'"},
  };
  for (const Case& c : cases) {
    const auto T = parseExtrinsicsYaml(c.text, "e.yaml");
    ASSERT_FALSE(T) << c.text;
    EXPECT_EQ(T.error().message, c.message) << c.text;
  }
}

TEST(ExtrinsicsYaml, MissingFile) {
  const auto T = loadExtrinsicsYaml("/nonexistent/ext.yaml");
  ASSERT_FALSE(T);
  EXPECT_EQ(T.error().message, "/nonexistent/ext.yaml: cannot open");
}

}  // namespace
}  // namespace ssl::config
