// The homing service's steps allocate nothing once running: a counting operator new over a
// lock-step run on the simulator, from acquisition to a held stand-off.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "hal/mock/mock_gpio.hpp"
#include "homing_service.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim_io/sim_yaml.hpp"
#include "sim_params.hpp"

namespace ssl::auv_homing {
namespace {

TEST(HomingServiceAlloc, CountingHookSeesAllocations) {
  testing::g_allocations = 0;
  testing::g_counting = true;
  auto v = std::make_unique<std::vector<int>>(100);
  testing::g_counting = false;
  EXPECT_GE(testing::g_allocations.load(), 2);
}

TEST(HomingServiceAlloc, StepsAllocateNothingWhileRunning) {
  auto cfg = sim_io::loadSimConfig(SSL_SOURCE_DIR "/sim/config/starbug.yaml",
                                   SSL_SOURCE_DIR "/tests/integration/worlds/facing.yaml");
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto w = sim::SimWorld::create(*cfg, 3);
  ASSERT_TRUE(w) << w.error().message;
  sim::SimWorld& world = *w;
  sim::SimTimeClock clock(world);
  const sim::SimNodesConfig nodes;
  sim::SimHal hal(world, clock, nodes);
  ServiceParams params;
  ASSERT_TRUE(applySimVehicle(*cfg, nodes, params));
  params.can.node.node_id = 1;
  hal::mock::MockGpioInput kill(0, false);
  hal::mock::MockGpioInput leak(0, false);
  auto svc = HomingService::create(
      params, ServiceIo{&hal.camera(), &hal.canBus(), &kill, &leak, nullptr}, clock.nowNs());
  ASSERT_TRUE(svc) << svc.error().message;
  HomingService& s = **svc;
  constexpr std::int64_t kTick = 2'000'000;
  constexpr std::int64_t kControlNs = 50'000'000;
  std::int64_t next_control = 0;
  long allocations = 0;
  ControlRecord r;
  bool saw_home = false;
  for (std::int64_t t = 0; t < 40'000'000'000; t += kTick) {
    hal.advance(kTick);  // the simulator (and its renderer) is not the service: not counted
    const std::int64_t now = clock.nowNs();
    // The first second is start-up (first frames, the tracker's first draw).
    testing::g_allocations = 0;
    testing::g_counting = now > 1'000'000'000;
    s.canStep(now);
    while (s.visionStep(0, now)) {
    }
    (void)s.trackerStep();
    if (now >= next_control || s.estimatePending()) {
      s.controlStep(now, 0);
      if (now >= next_control) next_control += kControlNs;
    }
    s.canStep(now);
    while (s.popRecord(r)) saw_home = saw_home || r.out.state == control::HomingState::kHome;
    testing::g_counting = false;
    allocations += testing::g_allocations.load();
  }
  EXPECT_TRUE(saw_home) << "the run never reached HOME: it did not exercise the whole loop";
  EXPECT_GT(s.stats().roi_frames, 30U);  // ROI frames ran too (measured: 62 of 800)
  EXPECT_EQ(allocations, 0);
}

}  // namespace
}  // namespace ssl::auv_homing
