// The tuning file: what SAVE writes reads back the same; every error names the file and line;
// the ranges come from the configuration, so a saved file cannot ratchet a gain.
#include "config/tuning_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace ssl::config {
namespace {

using control::TunableParam;

control::ControllerConfig configured() {
  control::ControllerConfig c;
  c.home.standoff_m = 2.0;
  c.yaw_pid.kp = 2.0;
  return c;
}

std::size_t at(TunableParam p) { return static_cast<std::size_t>(p); }

TEST(TuningFile, WhatIsSavedReadsBackTheSame) {
  TuningValues v;
  v.value[at(TunableParam::kYawKp)] = 3.25;
  v.present[at(TunableParam::kYawKp)] = true;
  v.value[at(TunableParam::kStandoff)] = 1.5;
  v.present[at(TunableParam::kStandoff)] = true;
  v.value[at(TunableParam::kCollisionThreshold)] = 420;
  v.present[at(TunableParam::kCollisionThreshold)] = true;
  const std::string text = formatTuningFile(v);
  EXPECT_NE(text.find("controller.yaw_pid.kp: 3.25\n"), std::string::npos) << text;
  Result<TuningValues> back = readTuningText(text, "params.yaml", configured());
  ASSERT_TRUE(back) << back.error().message;
  for (std::size_t i = 0; i < control::kTunableCount; ++i) {
    EXPECT_EQ(back->present[i], v.present[i]) << i;
    if (v.present[i]) {
      EXPECT_DOUBLE_EQ(back->value[i], v.value[i]) << i;
    }
  }
  control::ControllerConfig c = configured();
  applyTuning(*back, c);
  EXPECT_DOUBLE_EQ(c.yaw_pid.kp, 3.25);
  EXPECT_EQ(c.docked.collision_threshold_adc, 420);
  EXPECT_DOUBLE_EQ(c.yaw_pid.ki, configured().yaw_pid.ki);  // absent: unchanged
}

TEST(TuningFile, ErrorsNameTheFileTheLineAndTheField) {
  auto error = [](const std::string& text, const control::ControllerConfig& c = configured()) {
    Result<TuningValues> r = readTuningText(text, "params.yaml", c);
    return r ? std::string("(accepted)") : r.error().message;
  };
  EXPECT_EQ(error("controller.yaw_pid.kp: 2\ncontroller.yaw_pid.kq: 1\n")
                .rfind("params.yaml:2: controller.yaw_pid.kq: unknown key", 0),
            0u);
  // 4 x the configuration's 2: 8 is the top; a saved 8 cannot become 32 after a restart.
  const std::string range = error("\n\ncontroller.yaw_pid.kp: 9\n");
  EXPECT_EQ(range.rfind("params.yaml:3: controller.yaw_pid.kp: must be within 0..8", 0), 0u)
      << range;
  EXPECT_EQ(error("controller.docked.collision_threshold_adc: 4.5\n")
                .rfind("params.yaml:1: controller.docked.collision_threshold_adc: expected an "
                       "integer",
                       0),
            0u);
  EXPECT_EQ(error("controller.yaw_pid.kp: fast\n").rfind("params.yaml:1:", 0), 0u);
  EXPECT_EQ(error("controller.yaw_pid.kp: [1, 2\n").rfind("params.yaml:", 0), 0u);  // syntax
  EXPECT_EQ(
      error("controller.yaw_pid.kp: 2\ncontroller.yaw_pid.kp: 3\n").rfind("params.yaml:2:", 0),
      0u);  // duplicate
  control::ControllerConfig dock = configured();
  dock.home.standoff_m = 0.0;
  EXPECT_EQ(error("controller.home.standoff_m: 2\n", dock).rfind("params.yaml:1:", 0), 0u);
  EXPECT_EQ(error(""), "(accepted)");  // an empty file: no tuning
}

TEST(TuningFile, AtomicWriteReplacesAndAMissingFileIsNoTuning) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "ssl_tuning_file_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "params.yaml").string();
  Result<TuningValues> none = readTuningFile(path, configured());
  ASSERT_TRUE(none);
  for (const bool p : none->present) EXPECT_FALSE(p);
  ASSERT_TRUE(writeFileAtomically(path, "controller.yaw_pid.kp: 3\n"));
  ASSERT_TRUE(writeFileAtomically(path, "controller.yaw_pid.kp: 4\n"));
  Result<TuningValues> read = readTuningFile(path, configured());
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_DOUBLE_EQ(read->value[at(TunableParam::kYawKp)], 4.0);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  // A directory that does not exist: an error naming the file, nothing left behind.
  const Status bad = writeFileAtomically((dir / "no" / "params.yaml").string(), "x: 1\n");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("params.yaml.tmp: cannot create"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ssl::config
