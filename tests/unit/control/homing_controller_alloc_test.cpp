// HomingController::step and ThrusterAllocator::allocate allocate nothing.
//
// Two hooks, so that neither path can hide an allocation: global operator new is replaced
// (C++ containers), and malloc is wrapped at link time (-Wl,--wrap=malloc: Eigen's dynamic
// matrices call std::malloc directly, from the ssl_control objects linked into this test).
// The hooks count calls while `g_counting` is set; this file is its own test executable.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "control/homing_controller.hpp"
#include "vehicle_fixture.hpp"

// The counting global operator new / delete (this file is its own test executable).
#include "alloc_counter.hpp"

extern "C" void* __real_malloc(std::size_t size);   // NOLINT(bugprone-reserved-identifier)
extern "C" void* __wrap_malloc(std::size_t size) {  // NOLINT(bugprone-reserved-identifier)
  // operator new above calls malloc too, so an allocation through it counts twice: the tests
  // below only tell zero from non-zero.
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  return __real_malloc(size);
}

namespace ssl::control {
namespace {

// Without this the zero below would prove nothing.
TEST(ControllerAlloc, HooksSeeBothKindsOfAllocation) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<int>(100);
  Eigen::MatrixXd m(40, 40);
  m.setZero();
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 2);
  EXPECT_EQ(m(3, 3), 0.0);
  delete v;
}

// A whole mission on the plant: search, align, home, a lost target, docking, the failsafes.
TEST(ControllerAlloc, StepAllocatesNothingInAnyState) {
  ControllerConfig c = test::testConfig();
  c.home.standoff_m = 0.0;
  test::Sim sim(c);
  sim.history.reserve(10000);            // the test's own record, not the controller
  sim.world.target_m = {0.0, 5.0, 1.5};  // 90 degrees to the right
  std::array<int, 6> seen_states{};
  g_allocations = 0;
  g_counting = true;
  for (int i = 0; i < 6000; ++i) {
    const double t = i * 0.05;
    sim.world.target_present = !(t > 7 && t < 8);  // lost for 1 s while aligning
    const auto& r = sim.step([&](ControllerInputs& in) {
      in.can_bus_off = t > 260 && t < 265;  // SAFE after DOCKED, then SEARCH again
      in.kill_switch = t > 280;
    });
    ++seen_states[static_cast<int>(r.state)];
  }
  const Allocation a = sim.controller().allocator().allocate(Wrench::Constant(100.0));
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(a.saturated);
  // The run did go through every state.
  for (int s = 0; s < 6; ++s) {
    EXPECT_GT(seen_states[s], 0) << stateName(static_cast<HomingState>(s));
  }
}

}  // namespace
}  // namespace ssl::control
