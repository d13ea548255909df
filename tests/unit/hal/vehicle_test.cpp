// The vehicle devices on the mock HAL: thrusters (rate, zero on every way out, limiter,
// deadman, ESC telemetry), IMU, depth, collision, kill switch, leak sensor, lights.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hal/dronecan/msg/ahrs_solution.hpp"
#include "hal/dronecan/msg/esc_status.hpp"
#include "hal/dronecan/msg/key_value.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/msg/raw_imu.hpp"
#include "hal/dronecan/msg/static_pressure.hpp"
#include "hal/dronecan/msg/static_temperature.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/mock/mock_can_bus.hpp"
#include "hal/mock/mock_gpio.hpp"
#include "hal/vehicle/collision_sensor.hpp"
#include "hal/vehicle/depth_sensor.hpp"
#include "hal/vehicle/imu.hpp"
#include "hal/vehicle/kill_switch.hpp"
#include "hal/vehicle/leak_sensor.hpp"
#include "hal/vehicle/lights.hpp"
#include "hal/vehicle/thrusters.hpp"

namespace ssl::hal {
namespace {

using namespace dronecan;
constexpr std::int64_t kMs = 1'000'000;

// Our node (id 10) and one peer (ESCs, sensors) sharing a wire through two mock buses.
struct Rig {
  ManualClock clock;
  mock::MockCanBus bus{clock};
  mock::MockCanBus peer_bus{clock};
  DroneCanNode node{bus, {.node_id = 10, .heartbeat_period_ns = 1'000'000'000}};
  DroneCanNode peer{peer_bus, {.node_id = 30, .heartbeat_period_ns = 1'000'000'000}};

  template <typename Msg>
  void peerSends(const Msg& m) {
    ASSERT_EQ(peer.publish(m, 16, clock.nowNs()), IoResult::kOk);
    for (const CanFrame& f : peer_bus.sent()) bus.queueRx(f);
    peer_bus.clearSent();
    node.poll(clock.nowNs());
  }
  // The RawCommands our node sent, decoded (other traffic, e.g. heartbeats, skipped).
  std::vector<msg::RawCommand> commandsSent() {
    TransferReceiver rx;
    rx.accept(msg::RawCommand::kType);
    std::vector<msg::RawCommand> out;
    for (const CanFrame& f : bus.sent()) {
      RxTransfer t;
      if (!rx.push(f, t)) continue;
      msg::RawCommand rc;
      EXPECT_TRUE(msg::RawCommand::decode(t.payload, rc));
      out.push_back(rc);
    }
    return out;
  }
};

// --- Thrusters ------------------------------------------------------------------------

TEST(Thrusters, ValidateRejectsBadConfigurations) {
  EXPECT_TRUE(Thrusters::validate({}).ok());
  ThrustersConfig c;
  c.rate_hz = 20;
  EXPECT_FALSE(Thrusters::validate(c).ok());
  c = {};
  c.count = 9;
  EXPECT_FALSE(Thrusters::validate(c).ok());
  c = {};
  c.limit[2] = 1.5f;
  const Status s = Thrusters::validate(c);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("limit[2]"), std::string::npos);
}

TEST(Thrusters, SendsAtTheConfiguredRateAndZeroWhileDisarmed) {
  Rig rig;
  Thrusters th(rig.node, {.count = 4, .rate_hz = 100.0});
  for (std::int64_t t = 0; t < 1000 * kMs; t += kMs) th.poll(t);
  const auto cmds = rig.commandsSent();
  EXPECT_EQ(cmds.size(), 100u);  // t = 0, 10, ..., 990 ms
  EXPECT_EQ(th.counters().commands_sent, 100u);
  for (const auto& rc : cmds) {
    ASSERT_EQ(rc.count, 4u);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(rc.cmd[i], 0);
  }
}

TEST(Thrusters, ArmedCommandLimiterAndReversal) {
  Rig rig;
  ThrustersConfig c{.count = 4, .rate_hz = 50.0};
  c.limit[1] = 0.5f;
  c.reversed[2] = true;
  Thrusters th(rig.node, c);
  th.arm();
  const std::vector<float> sp{0.5f, 0.9f, 0.25f, std::nanf("")};
  th.setCommand(sp, 0);
  th.poll(0);
  const auto cmds = rig.commandsSent();
  ASSERT_EQ(cmds.size(), 1u);
  EXPECT_EQ(cmds[0].cmd[0], 4096);   // lround(0.5 * 8191) = lround(4095.5)
  EXPECT_EQ(cmds[0].cmd[1], 4096);   // 0.9 limited to 0.5
  EXPECT_EQ(cmds[0].cmd[2], -2048);  // reversed: lround(-0.25 * 8191) = lround(-2047.75)
  EXPECT_EQ(cmds[0].cmd[3], 0);      // NaN
  const std::vector<float> full{1.0f, -1.0f, -1.0f, 1.0f};
  th.setCommand(full, 10 * kMs);
  th.poll(20 * kMs);
  EXPECT_EQ(th.lastCommand()[0], 8191);
  EXPECT_EQ(th.lastCommand()[1], -4096);  // limit 0.5
  EXPECT_EQ(th.lastCommand()[2], 8191);   // reversed
}

TEST(Thrusters, StaleSetpointDisarmStopAndDestructionGiveZero) {
  Rig rig;
  auto th = std::make_unique<Thrusters>(
      rig.node, ThrustersConfig{.count = 4, .rate_hz = 100.0, .setpoint_timeout_ns = 50 * kMs});
  th->arm();
  const std::vector<float> sp{0.2f, 0.2f, 0.2f, 0.2f};
  th->setCommand(sp, 0);
  th->poll(0);
  EXPECT_EQ(th->lastCommand()[0], 1638);
  th->poll(60 * kMs);  // setpoint 60 ms old: the deadman zeroes it
  EXPECT_EQ(th->lastCommand()[0], 0);
  EXPECT_EQ(th->counters().stale_setpoints, 1u);
  th->setCommand(sp, 60 * kMs);
  th->poll(70 * kMs);
  EXPECT_EQ(th->lastCommand()[0], 1638);
  th->disarm(71 * kMs);  // zero at once, not at the next slot
  EXPECT_EQ(th->lastCommand()[0], 0);
  EXPECT_FALSE(th->armed());
  th->arm();
  th->setCommand(sp, 72 * kMs);
  th->poll(80 * kMs);
  EXPECT_EQ(th->lastCommand()[0], 1638);
  EXPECT_EQ(th->stop(81 * kMs), IoResult::kOk);
  EXPECT_EQ(th->lastCommand()[0], 0);
  EXPECT_FALSE(th->armed());
  th->arm();  // armed again but with no fresh setpoint: still zero
  th->poll(90 * kMs);
  EXPECT_EQ(th->lastCommand()[0], 0);
  th->setCommand(sp, 95 * kMs);
  th->poll(100 * kMs);
  EXPECT_EQ(th->lastCommand()[0], 1638);
  th.reset();  // destruction
  const auto cmds = rig.commandsSent();
  ASSERT_FALSE(cmds.empty());
  EXPECT_EQ(cmds.back().cmd[0], 0);
  EXPECT_EQ(cmds.back().count, 4u);
}

TEST(Thrusters, EightThrustersGoOutAsMultiFrameTransfers) {
  Rig rig;
  Thrusters th(rig.node, {.count = 8, .rate_hz = 200.0});
  th.arm();
  std::vector<float> sp(8);
  for (std::size_t i = 0; i < 8; ++i) sp[i] = -1.0f + 0.25f * static_cast<float>(i);
  th.setCommand(sp, 0);
  for (std::int64_t t = 0; t < 100 * kMs; t += kMs) th.poll(t);
  const auto cmds = rig.commandsSent();
  ASSERT_EQ(cmds.size(), 20u);            // 200 Hz for 100 ms
  EXPECT_EQ(rig.bus.sent().size(), 60u);  // 3 frames each (14 bytes + CRC)
  EXPECT_EQ(cmds[5].cmd[0], -8191);
  EXPECT_EQ(cmds[5].cmd[4], 0);
  EXPECT_EQ(cmds[5].cmd[7], 6143);  // lround(0.75 * 8191)
}

TEST(Thrusters, LatePollSkipsSlotsInsteadOfBursting) {
  Rig rig;
  Thrusters th(rig.node, {.count = 4, .rate_hz = 100.0});
  th.poll(0);
  th.poll(55 * kMs);  // serves the 10 ms slot late; 20, 30, 40, 50 are skipped
  th.poll(56 * kMs);  // next slot: 65 ms
  EXPECT_EQ(th.counters().commands_sent, 2u);
  EXPECT_EQ(th.counters().missed_slots, 4u);
  th.poll(65 * kMs);
  EXPECT_EQ(th.counters().commands_sent, 3u);
}

TEST(Thrusters, NewSetpointGoesOutAtOnceAtMostEveryHalfPeriod) {
  Rig rig;
  Thrusters th(rig.node, {.count = 4, .rate_hz = 100.0, .send_on_new_setpoint = true});
  th.arm();
  const std::vector<float> a{0.2f, 0.2f, 0.2f, 0.2f};
  const std::vector<float> b{0.4f, 0.4f, 0.4f, 0.4f};
  const std::vector<float> c{0.6f, 0.6f, 0.6f, 0.6f};
  th.setCommand(a, 0);
  th.poll(0);  // first send: 1638
  th.poll(3 * kMs);
  EXPECT_EQ(th.counters().commands_sent, 1u);
  th.setCommand(b, 6 * kMs);
  th.poll(6 * kMs);  // 6 ms after the last send (>= 5): at once, not at the 10 ms slot
  EXPECT_EQ(th.counters().commands_sent, 2u);
  EXPECT_EQ(th.lastCommand()[0], 3276);  // lround(0.4 * 8191)
  EXPECT_EQ(th.counters().early_sends, 1u);
  th.poll(10 * kMs);  // the keep-alive restarted from 6 ms: next slot 16 ms
  EXPECT_EQ(th.counters().commands_sent, 2u);
  th.setCommand(c, 10 * kMs);
  th.poll(10 * kMs);  // 4 ms after the last send: waits (the bus load stays bounded)
  EXPECT_EQ(th.counters().commands_sent, 2u);
  th.poll(11 * kMs);  // 5 ms after: the half period has passed, so it goes now
  EXPECT_EQ(th.counters().commands_sent, 3u);
  EXPECT_EQ(th.lastCommand()[0], 4915);  // lround(0.6 * 8191)
  EXPECT_EQ(th.counters().early_sends, 2u);
  th.poll(21 * kMs);  // the keep-alive slot, 10 ms after
  EXPECT_EQ(th.counters().commands_sent, 4u);
  EXPECT_EQ(th.counters().early_sends, 2u);
}

TEST(Thrusters, NewSetpointWaitsForItsSlotWhenSendingAtOnceIsOff) {
  Rig rig;
  Thrusters th(rig.node, {.count = 4, .rate_hz = 100.0, .send_on_new_setpoint = false});
  th.arm();
  const std::vector<float> a{0.2f, 0.2f, 0.2f, 0.2f};
  th.poll(0);
  th.setCommand(a, 6 * kMs);
  th.poll(6 * kMs);
  EXPECT_EQ(th.counters().commands_sent, 1u);
  EXPECT_EQ(th.lastCommand()[0], 0);
  th.poll(10 * kMs);
  EXPECT_EQ(th.lastCommand()[0], 1638);
  EXPECT_EQ(th.counters().early_sends, 0u);
}

TEST(Thrusters, DisarmedSetpointsAreNotSentEarly) {
  Rig rig;
  Thrusters th(rig.node, {.count = 4, .rate_hz = 100.0, .send_on_new_setpoint = true});
  const std::vector<float> a{0.2f, 0.2f, 0.2f, 0.2f};
  th.poll(0);
  th.setCommand(a, 6 * kMs);
  th.poll(6 * kMs);
  EXPECT_EQ(th.counters().commands_sent, 1u);
  th.poll(10 * kMs);
  EXPECT_EQ(th.lastCommand()[0], 0);  // disarmed: zero
}

TEST(Thrusters, BusRefusalIsCounted) {
  Rig rig;
  Thrusters th(rig.node, {.count = 4, .rate_hz = 100.0});
  rig.bus.setTxRoom(0);
  th.poll(0);
  EXPECT_EQ(th.counters().send_failures, 1u);
  EXPECT_EQ(th.stop(1), IoResult::kWouldBlock);
}

TEST(Thrusters, EscStatusTelemetryAndRxCheck) {
  Rig rig;
  Thrusters th(rig.node, {.count = 4, .rate_hz = 100.0});
  for (int k = 0; k < 10; ++k) {
    rig.clock.set(k * 100 * kMs);
    msg::EscStatus s;
    s.esc_index = 2;
    s.rpm = 1500 + k;
    s.voltage_v = 16.0f;
    rig.peerSends(s);
  }
  const auto& e = th.esc(2);
  EXPECT_TRUE(e.seen);
  EXPECT_EQ(e.status.rpm, 1509);
  EXPECT_EQ(e.source_node_id, 30);
  EXPECT_EQ(e.check.health(rig.clock.nowNs()), RxHealth::kOk);
  EXPECT_EQ(e.check.health(rig.clock.nowNs() + 600 * kMs), RxHealth::kTimedOut);
  EXPECT_EQ(th.esc(0).check.health(rig.clock.nowNs()), RxHealth::kNeverSeen);
  msg::EscStatus bad;
  bad.esc_index = 6;  // we drive 4
  rig.peerSends(bad);
  EXPECT_EQ(th.counters().status_bad_index, 1u);
}

// --- IMU ------------------------------------------------------------------------------

TEST(Imu, SolutionGivesNormalisedAttitudeRateAndAcceleration) {
  Rig rig;
  Imu imu(rig.node, {.node_id = 30});
  msg::AhrsSolution s;
  s.timestamp_usec = 123456;
  const float h = std::sqrt(0.5f);
  s.orientation_xyzw = {0.0f, 0.0f, h, h};  // 90 deg yaw
  s.angular_velocity_rad_s = {0.1f, -0.2f, 0.3f};
  s.linear_acceleration_m_s2 = {0.0f, 0.0f, -9.81f};
  rig.clock.set(5 * kMs);
  rig.peerSends(s);
  ImuSample out;
  ASSERT_TRUE(imu.pop(out));
  EXPECT_TRUE(out.has_attitude);
  EXPECT_EQ(out.t_ns, 5 * kMs);
  EXPECT_EQ(out.t_sensor_usec, 123456u);
  const auto& q = out.q_ned_body_xyzw;
  EXPECT_NEAR(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], 1.0f, 1e-6f);
  EXPECT_NEAR(q[2], h, 1e-3f);  // float16: ~3 significant digits
  EXPECT_NEAR(out.angular_rate_body_rad_s[1], -0.2f, 2e-4f);
  EXPECT_NEAR(out.accel_body_m_s2[2], -9.81f, 5e-3f);
  EXPECT_FALSE(imu.pop(out));
  EXPECT_EQ(imu.solutionCheck().count(), 1u);
}

TEST(Imu, RawImuInvalidAndForeignSamples) {
  Rig rig;
  Imu imu(rig.node, {.node_id = 31, .use_solution = true, .use_raw_imu = true});
  msg::RawImu r;
  r.rate_gyro_latest_rad_s = {1.0f, 2.0f, 3.0f};
  rig.peerSends(r);  // from node 30, not 31
  EXPECT_EQ(imu.counters().other_node, 1u);
  Imu any(rig.node, {.node_id = 0, .use_solution = true, .use_raw_imu = true});
  rig.peerSends(r);
  ImuSample out;
  ASSERT_TRUE(any.pop(out));
  EXPECT_FALSE(out.has_attitude);
  EXPECT_EQ(out.source, ImuSample::Source::kRawImu);
  EXPECT_FLOAT_EQ(out.angular_rate_body_rad_s[2], 3.0f);
  msg::AhrsSolution s;
  s.orientation_xyzw = {0.5f, 0.5f, 0.5f, 0.6f};  // norm 1.044: not a rotation
  rig.peerSends(s);
  EXPECT_EQ(any.counters().invalid, 1u);
  s.orientation_xyzw = {0, 0, 0, 1};
  s.angular_velocity_rad_s[0] = std::numeric_limits<float>::infinity();
  rig.peerSends(s);
  EXPECT_EQ(any.counters().invalid, 2u);
}

TEST(Imu, QueueKeepsTheNewestOnOverflow) {
  Rig rig;
  Imu imu(rig.node, {});
  for (std::size_t k = 0; k < Imu::kQueueCapacity + 5; ++k) {
    msg::AhrsSolution s;
    s.timestamp_usec = k;
    rig.peerSends(s);
  }
  EXPECT_EQ(imu.counters().overflow, 5u);
  ImuSample out;
  ASSERT_TRUE(imu.pop(out));
  EXPECT_EQ(out.t_sensor_usec, 5u);
  EXPECT_EQ(imu.latest().t_sensor_usec, Imu::kQueueCapacity + 4);
}

// --- Depth ----------------------------------------------------------------------------

TEST(DepthSensor, PressureToDepthWithTheConfiguredWater) {
  Rig rig;
  const DepthConfig cfg{.water_density_kg_m3 = 1025.0, .surface_pressure_pa = 101325.0};
  ASSERT_TRUE(DepthSensor::validate(cfg).ok());
  DepthSensor depth(rig.node, cfg);
  // 2 m of sea water: 101325 + 1025 * 9.80665 * 2 = 121428.6 Pa.
  msg::StaticPressure p;
  p.static_pressure_pa = 121428.6f;
  p.static_pressure_variance_pa2 = 100.0f;
  rig.peerSends(p);
  ASSERT_TRUE(depth.hasSample());
  EXPECT_NEAR(depth.latest().depth_m, 2.0, 1e-3);  // float32 pressure: ~4 mm resolution
  const double rho_g = 1025.0 * 9.80665;
  EXPECT_NEAR(depth.latest().depth_variance_m2, 100.0 / (rho_g * rho_g), 1e-12);
  EXPECT_TRUE(std::isnan(depth.latest().temperature_k));
  msg::StaticTemperature t;
  t.static_temperature_k = 285.0f;
  rig.peerSends(t);
  rig.peerSends(p);
  EXPECT_FLOAT_EQ(static_cast<float>(depth.latest().temperature_k), 285.0f);
  // Fresh water reads deeper for the same pressure.
  Rig rig2;
  DepthSensor fresh(rig2.node, {.water_density_kg_m3 = 997.0});
  rig2.peerSends(p);
  EXPECT_NEAR(fresh.latest().depth_m, 20103.6 / (997.0 * 9.80665), 1e-3);
}

TEST(DepthSensor, RejectsImplausibleReadingsAndZeroes) {
  Rig rig;
  DepthSensor depth(rig.node, {});
  msg::StaticPressure p;
  p.static_pressure_pa = 1e9f;  // beyond the sensor's range
  rig.peerSends(p);
  p.static_pressure_pa = std::nanf("");
  rig.peerSends(p);
  EXPECT_EQ(depth.counters().invalid, 2u);
  EXPECT_FALSE(depth.hasSample());
  EXPECT_FALSE(depth.zeroAtLatest());
  p.static_pressure_pa = 101000.0f;
  rig.peerSends(p);
  ASSERT_TRUE(depth.zeroAtLatest());
  p.static_pressure_pa = 101000.0f + 10055.0f;  // ~1 m
  rig.peerSends(p);
  EXPECT_NEAR(depth.latest().depth_m, 10055.0 / (1025.0 * 9.80665), 1e-3);
  EXPECT_FALSE(DepthSensor::validate({.water_density_kg_m3 = 10.0}).ok());
}

// --- Collision ------------------------------------------------------------------------

TEST(CollisionSensor, KeyFilterAndHysteresis) {
  Rig rig;
  CollisionSensor col(rig.node, {});
  auto send = [&](const char* key, float v, std::int64_t t) {
    msg::KeyValue kv;
    kv.value = v;
    kv.setKey(key);
    rig.clock.set(t);
    rig.peerSends(kv);
  };
  send("col", 0.2f, 0);
  EXPECT_FALSE(col.contact());
  send("bat", 5.0f, kMs);  // other debug traffic
  EXPECT_EQ(col.counters().other_key, 1u);
  EXPECT_FALSE(col.contact());
  send("col", 1.2f, 2 * kMs);
  EXPECT_TRUE(col.contact());
  EXPECT_EQ(col.contactSinceNs(), 2 * kMs);
  send("col", 0.9f, 3 * kMs);  // between release and contact: still in contact
  EXPECT_TRUE(col.contact());
  send("col", 0.7f, 4 * kMs);
  EXPECT_FALSE(col.contact());
  send("col", 1.0f, 5 * kMs);
  EXPECT_EQ(col.counters().contacts, 2u);
  EXPECT_FLOAT_EQ(col.voltage(), 1.0f);
  EXPECT_EQ(col.rxCheck().count(), 5u);
  CollisionConfig bad;
  bad.release_v = 2.0f;
  EXPECT_FALSE(CollisionSensor::validate(bad).ok());
}

// --- GPIO devices ---------------------------------------------------------------------

TEST(KillSwitch, KillsOnEdgeLatchesAndFailsSafe) {
  mock::MockGpioInput line(5 * kMs, false);
  KillSwitch ks(line, {.kill_when_active = true, .latching = true}, 0);
  EXPECT_FALSE(ks.killed());
  line.bouncyEdge(true, 10 * kMs, 3, kMs);  // pressed, bouncing
  ks.poll(14 * kMs);
  EXPECT_FALSE(ks.killed());  // not stable for 5 ms yet
  ks.poll(18 * kMs);
  EXPECT_TRUE(ks.killed());
  EXPECT_EQ(ks.killedAtNs(), 13 * kMs);  // the edge that settled
  EXPECT_FALSE(ks.reset(19 * kMs));      // still pressed
  line.rawEdge(false, 20 * kMs);
  ks.poll(30 * kMs);
  EXPECT_TRUE(ks.killed());  // latched
  EXPECT_TRUE(ks.reset(31 * kMs));
  EXPECT_FALSE(ks.killed());
  line.setFailing(true);
  ks.poll(40 * kMs);
  EXPECT_TRUE(ks.killed());
  EXPECT_EQ(ks.counters().read_errors, 1u);
  EXPECT_EQ(ks.counters().kills, 2u);
}

TEST(KillSwitch, NonLatchingRunKeyAndUnreadableStart) {
  mock::MockGpioInput key(0, true);  // key in place: line active
  KillSwitch ks(key, {.kill_when_active = false, .latching = false}, 0);
  EXPECT_FALSE(ks.killed());
  key.rawEdge(false, kMs);  // key pulled
  ks.poll(kMs);
  EXPECT_TRUE(ks.killed());
  key.rawEdge(true, 2 * kMs);
  ks.poll(2 * kMs);
  EXPECT_FALSE(ks.killed());
  mock::MockGpioInput dead(0, false);
  dead.setFailing(true);
  KillSwitch ks2(dead, {}, 0);
  EXPECT_TRUE(ks2.killed());
}

TEST(LeakSensor, LeakLatchesAndFaultAlarms) {
  mock::MockGpioInput probe(kMs, false);
  LeakSensor leak(probe, 0);
  EXPECT_FALSE(leak.alarm());
  probe.rawEdge(true, 5 * kMs);
  probe.rawEdge(false, 5 * kMs + 200'000);  // a 0.2 ms splash: filtered
  leak.poll(10 * kMs);
  EXPECT_FALSE(leak.leak());
  probe.rawEdge(true, 20 * kMs);
  leak.poll(22 * kMs);
  EXPECT_TRUE(leak.leak());
  EXPECT_EQ(leak.leakAtNs(), 20 * kMs);
  probe.rawEdge(false, 30 * kMs);
  leak.poll(40 * kMs);
  EXPECT_TRUE(leak.leak());  // water does not leave the hull
  mock::MockGpioInput dead(0, false);
  dead.setFailing(true);
  LeakSensor l2(dead, 0);
  EXPECT_TRUE(l2.fault());
  EXPECT_TRUE(l2.alarm());
  EXPECT_FALSE(l2.leak());
}

TEST(Lights, OnOffAndBlinkPattern) {
  mock::MockGpioOutput out;
  Lights lights(out, {.blink_on_ns = 100 * kMs, .blink_off_ns = 300 * kMs});
  lights.setMode(LightMode::kOn, 0);
  EXPECT_TRUE(out.get());
  lights.setMode(LightMode::kBlink, 1000 * kMs);
  std::vector<bool> levels;
  for (std::int64_t t = 1000 * kMs; t < 1800 * kMs; t += 50 * kMs) {
    lights.poll(t);
    levels.push_back(out.get());
  }
  // 400 ms period, on for the first 100 ms: on at +0, +50; off from +100 to +350.
  const std::vector<bool> expected{true, true, false, false, false, false, false, false,
                                   true, true, false, false, false, false, false, false};
  EXPECT_EQ(levels, expected);
  EXPECT_EQ(out.transitions(), 4u);  // off->on (kOn), then on->off, off->on, on->off
  out.setFailing(true);
  lights.setMode(LightMode::kOff, 2000 * kMs);
  EXPECT_EQ(lights.writeErrors(), 1u);
  out.setFailing(false);
  lights.poll(2001 * kMs);  // retried
  EXPECT_FALSE(out.get());
}

}  // namespace
}  // namespace ssl::hal
