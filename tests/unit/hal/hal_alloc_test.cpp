// The loop's CAN path allocates nothing: node poll, transfer reassembly, dispatch to the
// devices, RawCommand encode and send, GPIO devices. Global operator new is replaced by a
// counting one, so this file is its own test executable.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "hal/dronecan/msg/ahrs_solution.hpp"
#include "hal/dronecan/msg/esc_status.hpp"
#include "hal/dronecan/msg/key_value.hpp"
#include "hal/dronecan/msg/static_pressure.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/dronecan/node_monitor.hpp"
#include "hal/mock/mock_can_bus.hpp"
#include "hal/mock/mock_gpio.hpp"
#include "hal/vehicle/collision_sensor.hpp"
#include "hal/vehicle/depth_sensor.hpp"
#include "hal/vehicle/imu.hpp"
#include "hal/vehicle/kill_switch.hpp"
#include "hal/vehicle/lights.hpp"
#include "hal/vehicle/thrusters.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* counted(std::size_t size, std::size_t align) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (size == 0) size = 1;
  if (align <= alignof(std::max_align_t)) return std::malloc(size);
  return std::aligned_alloc(align, (size + align - 1) / align * align);
}
void* orThrow(std::size_t size, std::size_t align) {
  void* p = counted(size, align);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

// NOLINTBEGIN(misc-new-delete-overloads): every variant is replaced on purpose.
void* operator new(std::size_t n) { return orThrow(n, 0); }
void* operator new[](std::size_t n) { return orThrow(n, 0); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted(n, 0); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted(n, 0); }
void* operator new(std::size_t n, std::align_val_t a) {
  return orThrow(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return orThrow(n, static_cast<std::size_t>(a));
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted(n, static_cast<std::size_t>(a));
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  return counted(n, static_cast<std::size_t>(a));
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
// NOLINTEND(misc-new-delete-overloads)

namespace ssl::hal {
namespace {

using namespace dronecan;
constexpr std::int64_t kMs = 1'000'000;

TEST(HalAlloc, CountingHookSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<int>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 2);
}

TEST(HalAlloc, LoopAllocatesNothing) {
  // Set-up (allocates: buses reserve, devices subscribe).
  ManualClock clock;
  mock::MockCanBus bus(clock, 8192, 8192);
  mock::MockCanBus peer_bus(clock, 8192, 8192);
  DroneCanNode node(bus, {.node_id = 10});
  DroneCanNode peer(peer_bus, {.node_id = 30});
  Thrusters thrusters(node, {.count = 8, .rate_hz = 200.0});
  Imu imu(node, {});
  DepthSensor depth(node, {});
  CollisionSensor collision(node, {});
  NodeMonitor monitor;
  ASSERT_TRUE(node.subscribe(msg::NodeStatus::kType, monitor));
  mock::MockGpioInput kill_line(5 * kMs, false);
  KillSwitch kill(kill_line, {}, 0);
  mock::MockGpioOutput lamp;
  Lights lights(lamp, {});
  lights.setMode(LightMode::kBlink, 0);
  thrusters.arm();
  std::vector<float> setpoint(8, 0.3f);

  // What the peer will send each cycle, encoded once.
  msg::AhrsSolution sol;
  msg::StaticPressure sp;
  sp.static_pressure_pa = 110000.0f;
  msg::EscStatus es;
  msg::KeyValue kv;
  kv.value = 0.5f;
  kv.setKey("col");

  g_allocations = 0;
  for (int cycle = 0; cycle < 2000; ++cycle) {
    const std::int64_t t = cycle * kMs;
    clock.set(t);
    // The peer's traffic reaches our bus: scaffolding, not counted.
    g_counting = false;
    peer.publish(sol, 16, t);
    if (cycle % 10 == 0) peer.publish(sp, 16, t);
    if (cycle % 20 == 0) {
      es.esc_index = static_cast<std::uint8_t>(cycle / 20 % 8);
      peer.publish(es, 16, t);
    }
    if (cycle % 20 == 5) peer.publish(kv, 16, t);
    peer.poll(t);
    for (const CanFrame& f : peer_bus.sent()) bus.queueRx(f);
    peer_bus.clearSent();
    if (bus.sent().size() > 4000) bus.clearSent();
    // Everything our loop does is counted.
    g_counting = true;
    node.poll(t);
    thrusters.setCommand(setpoint, t);
    thrusters.poll(t);
    ImuSample s;
    while (imu.pop(s)) {
    }
    kill.poll(t);
    lights.poll(t);
    g_counting = false;
  }
  EXPECT_EQ(g_allocations.load(), 0);
  // And the loop did its work.
  EXPECT_EQ(imu.counters().samples, 2000u);
  EXPECT_EQ(depth.counters().samples, 200u);
  EXPECT_EQ(collision.counters().samples, 100u);
  EXPECT_EQ(thrusters.counters().commands_sent, 400u);  // 200 Hz over 2 s
  EXPECT_TRUE(thrusters.esc(7).seen);
  EXPECT_TRUE(monitor.isOnline(30, clock.nowNs()));
}

}  // namespace
}  // namespace ssl::hal
