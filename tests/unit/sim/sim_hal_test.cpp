// The simulator behind the HAL: the virtual CAN bus, the vehicle's DroneCAN nodes read by
// hal/vehicle's own devices, the ESCs driven by hal::Thrusters, and the camera's buffers.
#include "sim/hal/sim_hal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/dronecan/transfer_receiver.hpp"
#include "hal/vehicle/collision_sensor.hpp"
#include "hal/vehicle/depth_sensor.hpp"
#include "hal/vehicle/imu.hpp"
#include "hal/vehicle/thrusters.hpp"
#include "test_vehicles.hpp"

namespace ssl::sim {
namespace {

using testing::testConfig;
constexpr std::int64_t kMs = 1'000'000;

TEST(SimCanNetwork, BroadcastsToEveryOtherEndpoint) {
  hal::ManualClock clock(5 * kMs);
  SimCanNetwork net(clock);
  hal::CanBus* a = net.addNodeBus();
  hal::CanBus* b = net.addNodeBus();
  ASSERT_TRUE(a && b);
  hal::CanBus& vehicle = net.vehicleBus();

  const hal::CanFrame f = hal::CanFrame::extended(0x123456, {1, 2, 3});
  ASSERT_EQ(vehicle.send(f), hal::IoResult::kOk);
  hal::CanFrame got;
  EXPECT_EQ(a->receive(got), hal::IoResult::kWouldBlock);  // not before pump()
  EXPECT_EQ(net.pump(), 1U);
  ASSERT_EQ(a->receive(got), hal::IoResult::kOk);
  EXPECT_TRUE(got.sameContent(f));
  EXPECT_EQ(got.timestamp_ns, 5 * kMs);  // stamped at send
  ASSERT_EQ(b->receive(got), hal::IoResult::kOk);
  EXPECT_EQ(vehicle.receive(got), hal::IoResult::kWouldBlock);  // not echoed to the sender

  clock.advance(kMs);
  const hal::CanFrame g = hal::CanFrame::extended(0x42, {9});
  ASSERT_EQ(a->send(g), hal::IoResult::kOk);
  ASSERT_EQ(vehicle.receive(got), hal::IoResult::kOk);
  EXPECT_TRUE(got.sameContent(g));
  EXPECT_EQ(got.timestamp_ns, 6 * kMs);
  ASSERT_EQ(b->receive(got), hal::IoResult::kOk);
  EXPECT_EQ(a->receive(got), hal::IoResult::kWouldBlock);
  EXPECT_EQ(vehicle.counters().tx_ok, 1U);
  EXPECT_EQ(vehicle.counters().rx_ok, 1U);
}

TEST(SimCanNetwork, FullQueuesCountAndBusOffRefuses) {
  hal::ManualClock clock;
  SimCanNetwork net(clock);
  hal::CanBus* node = net.addNodeBus();
  hal::CanBus& vehicle = net.vehicleBus();
  const hal::CanFrame f = hal::CanFrame::extended(1, {0});
  // The vehicle reads nothing: its receive ring (kVehicleQueue = 2048 frames) overflows.
  for (int i = 0; i < 2100; ++i) ASSERT_EQ(node->send(f), hal::IoResult::kOk);
  EXPECT_EQ(vehicle.counters().rx_overflow, 2100U - SimCanNetwork::kVehicleQueue);
  // Nobody pumps: the vehicle's transmit ring fills and send() says so.
  int refused = 0;
  for (int i = 0; i < 2100; ++i) refused += vehicle.send(f) == hal::IoResult::kWouldBlock;
  EXPECT_EQ(refused, 2100 - static_cast<int>(SimCanNetwork::kVehicleQueue));
  EXPECT_EQ(vehicle.counters().tx_rejected, static_cast<std::uint64_t>(refused));

  net.setVehicleBusState(hal::CanBusState::kBusOff);
  EXPECT_EQ(vehicle.state(), hal::CanBusState::kBusOff);
  EXPECT_EQ(vehicle.send(f), hal::IoResult::kError);
  EXPECT_EQ(vehicle.counters().bus_off_count, 1U);
  net.setVehicleBusState(hal::CanBusState::kErrorActive);
  (void)net.pump();
  EXPECT_EQ(vehicle.send(f), hal::IoResult::kOk);
}

// The homing service's side as it will be: our node (id 1) with hal/vehicle's devices, all
// on the simulated bus, in lock-step on the simulated time.
struct ServiceRig {
  explicit ServiceRig(const SimConfig& config, std::uint64_t seed = 7)
      : world(std::move(SimWorld::create(config, seed)).value()),
        clock(world),
        sim(world, clock),
        node(sim.canBus(), hal::dronecan::NodeConfig{1, 500'000'000, 20, 256}),
        imu(node, hal::ImuConfig{}),
        depth(node, depthConfig()),
        collision(node, collisionConfig()),
        thrusters(node, thrustersConfig()) {}

  static hal::DepthConfig depthConfig() {
    hal::DepthConfig c;
    c.water_density_kg_m3 = 1000.0;  // the simulated tank is fresh water
    c.gravity_m_s2 = 9.81;
    return c;
  }
  static hal::CollisionConfig collisionConfig() {
    hal::CollisionConfig c;
    c.contact_v = static_cast<float>(300.0 / 1023.0 * 3.3);  // the controller's 300 counts
    c.release_v = 0.8F * c.contact_v;
    return c;
  }
  static hal::ThrustersConfig thrustersConfig() {
    hal::ThrustersConfig c;
    c.count = 5;
    c.rate_hz = 100.0;
    return c;
  }

  // Lock-step: 2 ms of simulation, then the service's node runs (one thread, one clock).
  void run(std::int64_t duration_ns) {
    const std::int64_t end = world.timeNs() + duration_ns;
    while (world.timeNs() < end) {
      sim.advance(2 * kMs);
      node.poll(clock.nowNs());
      thrusters.poll(clock.nowNs());
      hal::ImuSample s;
      while (imu.pop(s)) imu_samples.push_back(s);
    }
  }

  SimWorld world;
  SimTimeClock clock;
  SimHal sim;
  hal::dronecan::DroneCanNode node;
  hal::Imu imu;
  hal::DepthSensor depth;
  hal::CollisionSensor collision;
  hal::Thrusters thrusters;
  std::vector<hal::ImuSample> imu_samples;
};

TEST(SimHal, SensorsReachTheVehicleDevicesOverDroneCan) {
  SimConfig c = testConfig(5.0);
  c.world.start.position_world_m = Eigen::Vector3d(0.0, 0.0, 2.5);
  c.world.start.heading_rad = 0.6;
  ServiceRig rig(c);
  rig.run(2'000 * kMs);

  // IMU: 100 Hz ahrs.Solution, through float16.
  EXPECT_GE(rig.imu_samples.size(), 195U);
  EXPECT_LE(rig.imu_samples.size(), 200U);
  EXPECT_EQ(rig.imu.counters().invalid, 0U);
  const hal::ImuSample& last = rig.imu_samples.back();
  ASSERT_TRUE(last.has_attitude);
  const Eigen::Quaterniond q(last.q_ned_body_xyzw[3], last.q_ned_body_xyzw[0],
                             last.q_ned_body_xyzw[1], last.q_ned_body_xyzw[2]);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  // Heading 0.6 rad, with the AHRS's heading offset (1 sigma 0.02 rad) and float16.
  EXPECT_NEAR(std::atan2(R(1, 0), R(0, 0)), 0.6, 0.08);
  EXPECT_NEAR(last.accel_body_m_s2[2], -9.81, 0.2);
  EXPECT_EQ(last.source, hal::ImuSample::Source::kSolution);
  // Reception times are the simulated time (lock-step), 10 ms apart.
  EXPECT_EQ(rig.imu_samples[11].t_ns - rig.imu_samples[10].t_ns, 10 * kMs);

  // Depth: StaticPressure at 20 Hz, converted by hal::DepthSensor. The test vehicle is
  // neutrally buoyant and its sensor at the CG: 2.5 m.
  ASSERT_TRUE(rig.depth.hasSample());
  EXPECT_NEAR(rig.depth.latest().depth_m, 2.5, 0.02);
  EXPECT_NEAR(rig.depth.latest().temperature_k, 293.15, 0.125);  // float16: 0.25 K steps
  EXPECT_GE(rig.depth.counters().samples, 38U);

  // Collision: KeyValue "col" at 50 Hz, the ADC's baseline in volts, no contact.
  EXPECT_GE(rig.collision.counters().samples, 95U);
  EXPECT_NEAR(rig.collision.voltage(), 20.0 / 1023.0 * 3.3, 0.05);
  EXPECT_FALSE(rig.collision.contact());
}

// Fault injection in the nodes: a silent sensor sends nothing, a NaN IMU is refused by the
// Imu device (counted invalid), a stuck pressure sensor repeats its last reading.
TEST(SimHal, NodeFaultsReachTheVehicleDevices) {
  SimConfig c = testConfig(5.0);
  c.world.start.position_world_m = Eigen::Vector3d(0.0, 0.0, 2.5);
  ServiceRig rig(c);
  rig.run(500 * kMs);
  const std::size_t imu_before = rig.imu_samples.size();
  const std::uint64_t depth_before = rig.depth.counters().samples;
  ASSERT_GT(imu_before, 40U);
  ASSERT_GT(depth_before, 5U);

  SimNodeFaults f;
  f.imu_silent = true;
  f.depth_silent = true;
  rig.sim.nodes().setFaults(f);
  rig.run(500 * kMs);
  EXPECT_EQ(rig.imu_samples.size(), imu_before);
  EXPECT_EQ(rig.depth.counters().samples, depth_before);

  f = SimNodeFaults{};
  f.imu_non_finite = true;
  rig.sim.nodes().setFaults(f);
  rig.run(500 * kMs);
  EXPECT_EQ(rig.imu_samples.size(), imu_before);  // every sample refused...
  EXPECT_GE(rig.imu.counters().invalid, 45U);     // ...and counted
  EXPECT_GT(rig.depth.counters().samples, depth_before);

  // Stuck: the vehicle is moved 1 m down; the depth still reads the old 2.5 m.
  f = SimNodeFaults{};
  f.depth_stuck = true;
  rig.sim.nodes().setFaults(f);
  rig.run(200 * kMs);
  VehicleState moved = rig.world.vehicle();
  moved.p_world_m.z() += 1.0;
  rig.world.setVehicleState(moved);
  rig.run(500 * kMs);
  EXPECT_NEAR(rig.depth.latest().depth_m, 2.5, 0.05);
  rig.sim.nodes().setFaults(SimNodeFaults{});
  rig.run(200 * kMs);
  EXPECT_GT(rig.depth.latest().depth_m, 3.2);
}

TEST(SimHal, ThrustersDriveTheSimulatedEscs) {
  ServiceRig rig(testConfig(20.0));
  rig.run(100 * kMs);
  EXPECT_NEAR(rig.world.vehicle().v_body_m_s.norm(), 0.0, 1e-9);  // disarmed: zero commands
  rig.thrusters.arm();
  const std::vector<float> surge{0.5F, 0.5F, 0.0F, 0.0F, 0.0F};
  for (int i = 0; i < 300; ++i) {  // 3 s, the controller refreshing its setpoint at 100 Hz
    rig.thrusters.setCommand(surge, rig.clock.nowNs());
    rig.run(10 * kMs);
  }
  // int14 quantisation: 0.5 -> 4096 / 8191.
  EXPECT_NEAR(rig.sim.nodes().escCommands()[0], 0.5, 1.0 / 8191.0);
  EXPECT_NEAR(rig.world.thrusterCommands()[1], 0.5, 1.0 / 8191.0);
  EXPECT_EQ(rig.world.thrusterCommands()[2], 0.0);
  EXPECT_GT(rig.world.vehicle().v_body_m_s.x(), 0.3);
  // Every ESC reported esc.Status (10 Hz) to hal::Thrusters.
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_TRUE(rig.thrusters.esc(i).seen) << i;
    EXPECT_EQ(rig.thrusters.esc(i).source_node_id, 20 + i);
  }
  EXPECT_GT(rig.thrusters.esc(0).status.rpm, 1000);
  EXPECT_EQ(rig.thrusters.counters().status_bad_index, 0U);

  // The controller stops refreshing: hal::Thrusters' deadman zeroes the command after
  // 200 ms, and the ESCs apply it.
  rig.run(400 * kMs);
  EXPECT_EQ(rig.sim.nodes().escCommands()[0], 0.0);
}

TEST(SimHal, EscsStopWhenTheBusGoesSilent) {
  ServiceRig rig(testConfig(20.0));
  rig.thrusters.arm();
  const std::vector<float> surge{0.5F, 0.5F, 0.0F, 0.0F, 0.0F};
  rig.thrusters.setCommand(surge, rig.clock.nowNs());
  rig.run(100 * kMs);
  ASSERT_GT(rig.sim.nodes().escCommands()[0], 0.4);
  // The service dies: nothing polls the thrusters any more, the simulator runs on.
  for (int i = 0; i < 300; ++i) rig.sim.advance(2 * kMs);
  EXPECT_EQ(rig.sim.nodes().escCommands()[0], 0.0);  // the ESCs' own 500 ms timeout
  EXPECT_EQ(rig.world.thrusterCommands()[0], 0.0);
  EXPECT_GE(rig.sim.nodes().counters().esc_timeouts, 1U);
}

TEST(SimHal, DockingTripsTheCollisionSensorDevice) {
  ServiceRig rig(testConfig(2.0));  // nose 1.4 m from the board
  rig.thrusters.arm();
  const std::vector<float> surge{0.3F, 0.3F, 0.0F, 0.0F, 0.0F};
  bool contact = false;
  for (int i = 0; i < 2000 && !contact; ++i) {
    rig.thrusters.setCommand(surge, rig.clock.nowNs());
    rig.run(10 * kMs);
    contact = rig.collision.contact();
  }
  ASSERT_TRUE(contact);
  EXPECT_LT(rig.world.truth().nose_to_target_m, 0.1);
  EXPECT_EQ(rig.collision.counters().contacts, 1U);
}

TEST(SimHal, LockStepTrafficIsDeterministic) {
  const auto traffic = [](std::uint64_t seed) {
    SimConfig c = testConfig(5.0);
    c.world.current.gust_sigma_m_s = 0.05;
    Result<SimWorld> world = SimWorld::create(c, seed);
    SimTimeClock clock(*world);
    SimHal sim(*world, clock);
    sim.setRenderFrames(false);
    std::vector<hal::CanFrame> frames;
    for (int i = 0; i < 250; ++i) {
      sim.advance(2 * kMs);
      hal::CanFrame f;
      while (sim.canBus().receive(f) == hal::IoResult::kOk) frames.push_back(f);
    }
    return frames;
  };
  const std::vector<hal::CanFrame> a = traffic(3);
  const std::vector<hal::CanFrame> b = traffic(3);
  const std::vector<hal::CanFrame> other = traffic(4);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 300U);  // 0.5 s: 50 five-frame Solutions, ESC status, heartbeats...
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(a[i].sameContent(b[i]) && a[i].timestamp_ns == b[i].timestamp_ns) << i;
    differ += i < other.size() && !a[i].sameContent(other[i]);
  }
  EXPECT_GT(differ, 100U);  // the sensor noise is the seed's
}

TEST(SimCameraDevice, DeliversRenderedFramesThroughItsBuffers) {
  Result<SimWorld> world = SimWorld::create(testConfig(2.6), 5);
  ASSERT_TRUE(world.ok());
  SimTimeClock clock(*world);
  SimHal sim(*world, clock);
  hal::Camera& cam = sim.camera();
  EXPECT_EQ(cam.format().width, 640);
  EXPECT_EQ(cam.format().frame_rate_hz, 20.0);
  hal::CameraFrame f;
  EXPECT_EQ(cam.acquire(10 * kMs, f), hal::IoResult::kWouldBlock);  // lock-step: no wait

  sim.advance(50 * kMs);  // the first frame falls due
  ASSERT_EQ(cam.acquire(0, f), hal::IoResult::kOk);
  EXPECT_EQ(f.sequence, 0U);
  EXPECT_EQ(f.t_capture_ns, 50 * kMs);
  ASSERT_EQ(f.image.width, 640);
  // The pixels are the world's render of that frame.
  struct Grab : SampleSink {
    FrameEvent e;
    void onFrame(const FrameEvent& x) override { e = x; }
  };
  Result<SimWorld> twin = SimWorld::create(testConfig(2.6), 5);
  Grab grab;
  twin->step(50 * kMs, &grab);
  const Image<std::uint8_t> expected = twin->renderFrame(grab.e);
  int same = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) same += f.image.at(x, y) == expected.at(x, y);
  }
  EXPECT_EQ(same, 640 * 480);
  cam.release(f);
  cam.release(f);  // a second release is refused and counted
  EXPECT_EQ(sim.cameraDevice().badReleases(), 1U);

  // A consumer that holds every buffer: frames are dropped, the sequence shows the gap.
  std::vector<hal::CameraFrame> held;
  for (int i = 0; i < 6; ++i) {
    sim.advance(50 * kMs);
    hal::CameraFrame g;
    if (cam.acquire(0, g) == hal::IoResult::kOk) held.push_back(g);
  }
  EXPECT_EQ(held.size(), static_cast<std::size_t>(SimCameraDevice::kBuffers));
  EXPECT_EQ(sim.cameraDevice().droppedNoBuffer(), 2U);
  for (const hal::CameraFrame& g : held) cam.release(g);
  sim.advance(50 * kMs);
  ASSERT_EQ(cam.acquire(0, f), hal::IoResult::kOk);
  EXPECT_EQ(f.sequence, 7U);  // frames 5 and 6 were lost
  EXPECT_EQ(cam.counters().frames_ok, 6U);
  cam.release(f);
}

// Unplugged: no frames, acquire() fails, state() says so; frozen: frames keep coming with new
// stamps and numbers but the same pixels.
TEST(SimCameraDevice, UnpluggedAndFrozenFaults) {
  Result<SimWorld> world = SimWorld::create(testConfig(2.6), 5);
  ASSERT_TRUE(world.ok());
  SimTimeClock clock(*world);
  SimHal sim(*world, clock);
  hal::Camera& cam = sim.camera();
  SimCameraDevice& dev = sim.cameraDevice();
  hal::CameraFrame f;

  dev.setUnplugged(true);
  sim.advance(100 * kMs);
  EXPECT_EQ(cam.state(), hal::CameraState::kDisconnected);
  EXPECT_EQ(cam.acquire(0, f), hal::IoResult::kError);
  EXPECT_EQ(dev.droppedUnplugged(), 2U);
  dev.setUnplugged(false);
  EXPECT_EQ(cam.state(), hal::CameraState::kConnected);
  EXPECT_EQ(cam.acquire(0, f), hal::IoResult::kWouldBlock);  // nothing was queued meanwhile

  sim.advance(50 * kMs);
  ASSERT_EQ(cam.acquire(0, f), hal::IoResult::kOk);
  Image<std::uint8_t> first;
  first.reset(640, 480);
  for (int y = 0; y < 480; ++y) std::copy_n(f.image.row(y), 640, first.view().row(y));
  cam.release(f);
  dev.setFrozen(true);
  sim.advance(50 * kMs);
  ASSERT_EQ(cam.acquire(0, f), hal::IoResult::kOk);
  EXPECT_EQ(f.t_capture_ns, 200 * kMs);
  int same = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) same += f.image.at(x, y) == first.view().at(x, y);
  }
  EXPECT_EQ(same, 640 * 480);
  cam.release(f);
  dev.setFrozen(false);
  sim.advance(50 * kMs);
  ASSERT_EQ(cam.acquire(0, f), hal::IoResult::kOk);
  same = 0;
  for (int y = 0; y < 480; ++y) {
    for (int x = 0; x < 640; ++x) same += f.image.at(x, y) == first.view().at(x, y);
  }
  EXPECT_LT(same, 640 * 480) << "still frozen";  // the sensor noise differs
  cam.release(f);
}

TEST(SimCameraDevice, WaitsUpToTheTimeoutWithASleepFunction) {
  CameraParams p;
  hal::ManualClock clock(0);
  std::vector<std::int64_t> sleeps;
  SimCameraDevice cam(p, clock, [&](std::int64_t ns) {
    sleeps.push_back(ns);
    clock.advance(ns);
  });
  hal::CameraFrame f;
  EXPECT_EQ(cam.acquire(500'000, f), hal::IoResult::kWouldBlock);
  // 0.2 ms polls, the last one cut to the timeout.
  EXPECT_EQ(sleeps, (std::vector<std::int64_t>{200'000, 200'000, 100'000}));
  EXPECT_EQ(clock.nowNs(), 500'000);
}

// The real-time split: the simulator's thread sends (nodes) and pumps, the service's thread
// sends and receives. Every frame arrives, in order, none lost (run under ThreadSanitizer
// by the tsan preset).
TEST(SimCanNetwork, CrossesThreadsWithoutLoss) {
  const hal::SteadyClock clock;
  SimCanNetwork net(clock);
  hal::CanBus* node = net.addNodeBus();
  hal::CanBus& vehicle = net.vehicleBus();
  constexpr std::uint32_t kFrames = 50'000;
  // Each side keeps fewer frames in flight than the receiving queue holds (a live reader
  // keeps up in practice; here both are spinning threads).
  std::atomic<std::uint32_t> to_vehicle{0};
  std::atomic<std::uint32_t> to_node{0};
  std::atomic<bool> vehicle_in_order{true};
  std::thread service([&] {
    std::uint32_t sent = 0;
    hal::CanFrame f;
    while (to_vehicle.load() < kFrames || sent < kFrames) {
      if (sent < kFrames && sent < to_node.load() + 256 &&
          vehicle.send(hal::CanFrame::extended(sent, {})) == hal::IoResult::kOk) {
        ++sent;
      }
      while (vehicle.receive(f) == hal::IoResult::kOk) {
        if (f.id != to_vehicle.load()) vehicle_in_order = false;
        to_vehicle.fetch_add(1);
      }
    }
  });
  std::uint32_t sent = 0;
  bool node_in_order = true;
  hal::CanFrame f;
  while (to_node.load() < kFrames || sent < kFrames) {
    if (sent < kFrames && sent < to_vehicle.load() + 1000 &&
        node->send(hal::CanFrame::extended(sent, {})) == hal::IoResult::kOk) {
      ++sent;
    }
    (void)net.pump();
    while (node->receive(f) == hal::IoResult::kOk) {
      node_in_order = node_in_order && f.id == to_node.load();
      to_node.fetch_add(1);
    }
  }
  service.join();
  EXPECT_TRUE(vehicle_in_order.load());
  EXPECT_TRUE(node_in_order);
  EXPECT_EQ(to_vehicle.load(), kFrames);
  EXPECT_EQ(to_node.load(), kFrames);
  EXPECT_EQ(vehicle.counters().rx_overflow, 0U);
  EXPECT_EQ(node->counters().rx_overflow, 0U);
}

// The camera across threads: the simulator renders and delivers, the service acquires with
// a timeout (sleeping), reads and releases. Every frame is either received, in order, or
// counted as dropped (run under ThreadSanitizer by the tsan preset).
TEST(SimCameraDevice, HandsFramesAcrossThreads) {
  SimConfig c = testConfig(2.6);
  c.vehicle.camera.intrinsics = render::PinholeIntrinsics{80, 60, 62.5, 62.5, 39.5, 29.5};
  c.vehicle.camera.supersample = 1;
  c.vehicle.camera.fps = 500.0;
  Result<SimWorld> world = SimWorld::create(c, 5);
  ASSERT_TRUE(world.ok()) << world.error().message;
  const hal::SteadyClock clock;
  SimHal sim(*world, clock, SimNodesConfig{},
             [](std::int64_t ns) { std::this_thread::sleep_for(std::chrono::nanoseconds(ns)); });
  constexpr std::uint32_t kFrames = 300;
  std::atomic<bool> stop{false};
  std::vector<std::uint32_t> received;
  std::uint64_t checksum_errors = 0;
  std::thread service([&] {
    hal::Camera& cam = sim.camera();
    hal::CameraFrame f;
    while (!stop.load()) {
      if (cam.acquire(5 * kMs, f) != hal::IoResult::kOk) continue;
      received.push_back(f.sequence);
      // The frame is whole: the target's paper is brighter than the background.
      if (f.image.at(40, 30) < 100) ++checksum_errors;
      cam.release(f);
    }
  });
  while (world->counters().frames < kFrames) sim.advance(2 * kMs);
  // Let the consumer drain what is queued, then stop it.
  for (int i = 0;
       i < 1000 &&
       sim.cameraDevice().counters().frames_ok + sim.cameraDevice().droppedNoBuffer() < kFrames;
       ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  stop = true;
  service.join();
  EXPECT_EQ(received.size() + sim.cameraDevice().droppedNoBuffer(), kFrames);
  for (std::size_t i = 1; i < received.size(); ++i) ASSERT_GT(received[i], received[i - 1]);
  EXPECT_EQ(checksum_errors, 0U);
  EXPECT_EQ(sim.cameraDevice().badReleases(), 0U);
}

}  // namespace
}  // namespace ssl::sim
