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

// The counting global operator new / delete (this file is its own test executable).
#include "alloc_counter.hpp"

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
