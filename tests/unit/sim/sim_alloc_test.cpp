// SimWorld::step and SimHal::advance (without rendering) allocate nothing: the physics, the
// sensors, the target's schedule, the samples, their DroneCAN frames on the virtual bus and
// the ESCs. Global operator new is replaced by a counting one, so this file is its own test
// executable.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "sim/hal/sim_hal.hpp"
#include "test_vehicles.hpp"

// The counting global operator new / delete (this file is its own test executable).
#include "alloc_counter.hpp"

namespace ssl::sim {
namespace {

struct Counting {
  Counting() {
    g_allocations = 0;
    g_counting = true;
  }
  ~Counting() { g_counting = false; }
  [[nodiscard]] long count() const { return g_allocations.load(); }
};

TEST(SimAlloc, CountingHookSeesAllocations) {
  const Counting c;
  auto* p = new std::vector<int>(100);
  delete p;
  EXPECT_GE(c.count(), 2);
}

// A busy world: gusts, sway, a schedule, all sensors, frames due (not rendered).
SimConfig busy() {
  SimConfig c = testing::testConfig(3.0);
  c.world.current.gust_sigma_m_s = 0.05;
  c.world.placement.sway.translation_m = 0.02;
  TargetEvent move;
  move.t_s = 1.0;
  move.kind = TargetEventKind::kMove;
  move.by_m = Eigen::Vector3d(-0.1, 0.0, 0.0);
  move.duration_s = 1.0;
  c.world.placement.schedule = {move};
  return c;
}

struct Sink : SampleSink {
  std::uint64_t n = 0;
  void onImu(const ImuSample&) override { ++n; }
  void onDepth(const DepthSample&) override { ++n; }
  void onCollision(const CollisionSample&) override { ++n; }
  void onFrame(const FrameEvent&) override { ++n; }
};

TEST(SimAlloc, WorldStepAllocatesNothing) {
  SimConfig config = busy();
  config.world.current.gust_sigma_m_s = 0.0;  // gusts would carry it past the board
  Result<SimWorld> w = SimWorld::create(config, 1);
  ASSERT_TRUE(w.ok());
  const std::vector<double> u{0.3, 0.3, 0.0, 0.0, 0.0};
  Sink sink;
  w->step(10'000'000, &sink);  // warm-up outside the count
  bool touched = false;
  const Counting c;
  for (int i = 0; i < 800; ++i) {  // 8 s, into the board: the contact path runs too
    ASSERT_TRUE(w->setThrusterCommands(u).ok());
    w->step(10'000'000, &sink);
    touched = touched || w->truth().contact.compression_m > 0.0;
  }
  EXPECT_EQ(c.count(), 0);
  EXPECT_TRUE(touched);
  EXPECT_GT(sink.n, 900U);
}

TEST(SimAlloc, SimHalAdvanceAllocatesNothingWithoutRendering) {
  Result<SimWorld> w = SimWorld::create(busy(), 1);
  ASSERT_TRUE(w.ok());
  SimTimeClock clock(*w);
  SimHal sim(*w, clock);
  sim.setRenderFrames(false);
  sim.advance(10'000'000);
  const Counting c;
  hal::CanFrame f;
  std::uint64_t frames = 0;
  for (int i = 0; i < 1000; ++i) {
    sim.advance(2'000'000);
    while (sim.canBus().receive(f) == hal::IoResult::kOk) ++frames;
  }
  EXPECT_EQ(c.count(), 0);
  EXPECT_GT(frames, 1000U);
}

}  // namespace
}  // namespace ssl::sim
