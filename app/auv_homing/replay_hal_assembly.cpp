// The replay's HAL: a recording's camera and CAN bus, at the recorded pace or as fast as possible.
#include <chrono>
#include <iostream>
#include <optional>
#include <thread>
#include <utility>

#include "hal/mock/mock_gpio.hpp"
#include "hal_bundle.hpp"

namespace ssl::auv_homing {
namespace {

struct ReplayStorage final : HalStorage {
  explicit ReplayStorage(const hal::KillSwitchConfig& kill_switch)
      : kill(0, !kill_switch.kill_when_active) {}

  hal::SteadyClock steady;
  std::optional<recording::PacedClock> paced_clock;  // at the recorded pace only
  std::unique_ptr<recording::ReplayHal> replay;
  // A replay has no GPIO recorded: the kill switch reads "run" and the leak sensor "dry".
  hal::mock::MockGpioInput kill;
  hal::mock::MockGpioInput leak{0, false};
};

}  // namespace

Result<HalBundle> assembleReplayHal(const std::string& dir, recording::Manifest manifest,
                                    const hal::KillSwitchConfig& kill_switch, bool lockstep) {
  auto s = std::make_unique<ReplayStorage>(kill_switch);
  recording::ReplayHal::Options ropt;
  if (!lockstep) {
    s->paced_clock.emplace(s->steady, manifest.header.start_ns);
    ropt.clock = &*s->paced_clock;
    ropt.sleep_for = [](std::int64_t ns) {
      std::this_thread::sleep_for(std::chrono::nanoseconds(ns));
    };
  }
  ropt.on_error = [](const std::string& m) { std::cerr << "auv-homing: replay: " << m << "\n"; };
  auto r = recording::ReplayHal::open(dir, std::move(manifest), ropt);
  if (!r) return r.error().withContext("replay");
  s->replay = std::move(r).value();
  HalBundle b;
  b.io = auv_homing::ServiceIo{&s->replay->camera(), &s->replay->canBus(), &s->kill, &s->leak,
                               nullptr};
  b.clock = &s->replay->clock();
  b.can_interface = "replay0";
  // A replay keeps the tick it was recorded with.
  if (s->replay->manifest().header.tick_ns > 0) {
    b.lockstep_tick_ns = s->replay->manifest().header.tick_ns;
  }
  b.replay = s->replay.get();
  b.paced_clock = s->paced_clock ? &*s->paced_clock : nullptr;
  b.storage = std::move(s);
  return b;
}

}  // namespace ssl::auv_homing
