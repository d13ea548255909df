// The status LED's meaning per state, and hal::Lights driving a line with it.
#include "status_light.hpp"

#include <gtest/gtest.h>

#include "hal/mock/mock_gpio.hpp"

namespace ssl::auv_homing {
namespace {

using control::HomingState;
using hal::LightMode;

TEST(StatusLight, SteadyWhileTheTargetIsHeldBlinkingWhileLookingDarkWhenStopped) {
  EXPECT_EQ(statusLightMode(HomingState::kAlign), LightMode::kOn);
  EXPECT_EQ(statusLightMode(HomingState::kHome), LightMode::kOn);
  EXPECT_EQ(statusLightMode(HomingState::kDocked), LightMode::kOn);
  EXPECT_EQ(statusLightMode(HomingState::kSearch), LightMode::kBlink);
  EXPECT_EQ(statusLightMode(HomingState::kLost), LightMode::kBlink);
  EXPECT_EQ(statusLightMode(HomingState::kSafe), LightMode::kOff);
}

TEST(StatusLight, TheBlinkFollowsTheConfiguredPattern) {
  hal::mock::MockGpioOutput line;
  hal::Lights led(line, hal::LightsConfig{100'000'000, 300'000'000});
  led.setMode(statusLightMode(HomingState::kSearch), 0);
  int on = 0;
  for (std::int64_t t = 0; t < 4'000'000'000; t += 1'000'000) {  // 4 s polled at 1 kHz
    led.poll(t);
    on += line.get() ? 1 : 0;
  }
  EXPECT_NEAR(on, 1000, 10) << "100 ms on in every 400 ms";
  led.setMode(statusLightMode(HomingState::kSafe), 4'000'000'000);
  led.poll(4'001'000'000);
  EXPECT_FALSE(line.get());
}

}  // namespace
}  // namespace ssl::auv_homing
