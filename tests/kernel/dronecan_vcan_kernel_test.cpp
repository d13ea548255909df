// The vehicle's DroneCAN devices on SocketCAN/vcan: a second socket plays the ESC and AHRS node.
#include <gtest/gtest.h>
#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

#include "drivers/socketcan_bus.hpp"
#include "hal/candump_log.hpp"
#include "hal/dronecan/msg/ahrs_solution.hpp"
#include "hal/dronecan/msg/esc_status.hpp"
#include "hal/dronecan/msg/node_status.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/node.hpp"
#include "hal/dronecan/transfer_receiver.hpp"
#include "hal/vehicle/imu.hpp"
#include "hal/vehicle/thrusters.hpp"
#include "vm_env.hpp"

namespace ssl::drivers {
namespace {

namespace dc = hal::dronecan;
using hal::IoResult;
using kernel_test::vmEnv;

std::int64_t monoNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleepMs(int ms) { ::usleep(static_cast<useconds_t>(ms) * 1000); }

constexpr std::uint8_t kVehicleNode = 10;
constexpr std::uint8_t kPeerNode = 20;

// The other node: records the RawCommands and heartbeats it receives from the vehicle.
struct EscAndAhrsNode : dc::TransferHandler {
  std::vector<dc::msg::RawCommand> commands;
  int heartbeats_from_vehicle = 0;
  void onTransfer(const dc::RxTransfer& t) override {
    if (t.data_type_id == dc::msg::RawCommand::kType.id) {
      dc::msg::RawCommand cmd;
      ASSERT_TRUE(dc::msg::RawCommand::decode(t.payload, cmd));
      EXPECT_EQ(t.source_node_id, kVehicleNode);
      commands.push_back(cmd);
    } else if (t.data_type_id == dc::msg::NodeStatus::kType.id &&
               t.source_node_id == kVehicleNode) {
      ++heartbeats_from_vehicle;
    }
  }
};

class DroneCanVcan : public ::testing::Test {
 protected:
  void SetUp() override {
    SocketCanConfig config;
    config.interface = vmEnv("SSL_VM_CAN");
    auto a = SocketCanBus::open(config);
    auto b = SocketCanBus::open(config);
    ASSERT_TRUE(a.ok()) << a.error().message;
    ASSERT_TRUE(b.ok()) << b.error().message;
    vehicle_bus_ = std::move(a.value());
    peer_bus_ = std::move(b.value());
    dc::NodeConfig vc;
    vc.node_id = kVehicleNode;
    vc.heartbeat_period_ns = 100'000'000;
    vehicle_ = std::make_unique<dc::DroneCanNode>(*vehicle_bus_, vc);
    dc::NodeConfig pc;
    pc.node_id = kPeerNode;
    peer_ = std::make_unique<dc::DroneCanNode>(*peer_bus_, pc);
    ASSERT_TRUE(peer_->subscribe(dc::msg::RawCommand::kType, esc_));
    ASSERT_TRUE(peer_->subscribe(dc::msg::NodeStatus::kType, esc_));
  }
  // Both nodes' loops, once, at the current time.
  void step(hal::Thrusters* thrusters) {
    const std::int64_t now = monoNs();
    if (thrusters != nullptr) thrusters->poll(now);
    vehicle_->poll(now);
    peer_->poll(now);
  }
  std::unique_ptr<SocketCanBus> vehicle_bus_;
  std::unique_ptr<SocketCanBus> peer_bus_;
  std::unique_ptr<dc::DroneCanNode> vehicle_;
  std::unique_ptr<dc::DroneCanNode> peer_;
  EscAndAhrsNode esc_;
};

TEST_F(DroneCanVcan, ThrusterCommandsReachTheEscsAndTheirStatusComesBack) {
  hal::ThrustersConfig tc;
  tc.count = 4;
  tc.rate_hz = 100.0;
  ASSERT_TRUE(hal::Thrusters::validate(tc).ok());
  hal::Thrusters thrusters(*vehicle_, tc);
  thrusters.arm();
  const std::array<float, 4> setpoint{0.5f, -0.5f, 0.0f, 1.0f};
  for (int i = 0; i < 30; ++i) {
    thrusters.setCommand(setpoint, monoNs());
    step(&thrusters);
    for (std::uint8_t esc = 0; esc < 4; ++esc) {  // the ESCs answer with esc.Status
      dc::msg::EscStatus s;
      s.esc_index = esc;
      s.rpm = 1000 * (esc + 1);
      s.voltage_v = 16.0f;
      ASSERT_NE(peer_->publish(s, 16, monoNs()), IoResult::kError);
    }
    sleepMs(10);
  }
  step(&thrusters);
  ASSERT_GE(esc_.commands.size(), 10u);
  const dc::msg::RawCommand& got = esc_.commands.back();
  ASSERT_EQ(got.count, 4u);
  const auto sent = thrusters.lastCommand();
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(got.cmd[i], sent[i]) << "thruster " << i;
  EXPECT_GT(got.cmd[0], 4000);
  EXPECT_LT(got.cmd[1], -4000);
  EXPECT_EQ(got.cmd[2], 0);
  EXPECT_EQ(got.cmd[3], dc::msg::RawCommand::kMax);
  for (std::size_t esc = 0; esc < 4; ++esc) {
    EXPECT_TRUE(thrusters.esc(esc).seen) << esc;
    EXPECT_EQ(thrusters.esc(esc).status.rpm, static_cast<std::int32_t>(1000 * (esc + 1)));
    EXPECT_EQ(thrusters.esc(esc).source_node_id, kPeerNode);
  }
  EXPECT_GE(esc_.heartbeats_from_vehicle, 2);  // 300 ms at 10 Hz
  EXPECT_EQ(vehicle_bus_->counters().tx_rejected, 0u);

  // Stop: a zero command goes out at once.
  ASSERT_EQ(thrusters.stop(monoNs()), IoResult::kOk);
  sleepMs(5);
  step(nullptr);
  const dc::msg::RawCommand& last = esc_.commands.back();
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(last.cmd[i], 0) << "thruster " << i;
}

TEST_F(DroneCanVcan, AhrsSolutionFromThePeerBecomesAnImuSample) {
  hal::ImuConfig ic;
  ic.node_id = kPeerNode;
  hal::Imu imu(*vehicle_, ic);
  dc::msg::AhrsSolution sol;
  sol.timestamp_usec = 123456789;
  sol.orientation_xyzw = {0.0f, 0.0f, 0.70710678f, 0.70710678f};  // 90 deg yaw
  sol.angular_velocity_rad_s = {0.1f, -0.2f, 0.3f};
  sol.linear_acceleration_m_s2 = {0.0f, 0.0f, -9.81f};
  ASSERT_EQ(peer_->publish(sol, 8, monoNs()), IoResult::kOk);  // a multi-frame transfer
  hal::ImuSample sample;
  bool got = false;
  for (int i = 0; i < 100 && !got; ++i) {
    vehicle_bus_->waitReadable(10'000'000);
    step(nullptr);
    got = imu.pop(sample);
  }
  ASSERT_TRUE(got) << "decode errors " << imu.counters().decode_errors << ", bad CRC "
                   << vehicle_->rxCounters().bad_crc;
  EXPECT_EQ(sample.t_sensor_usec, 123456789u);
  EXPECT_TRUE(sample.has_attitude);
  EXPECT_NEAR(sample.q_ned_body_xyzw[2], 0.7071, 1e-3);  // float16 on the wire
  EXPECT_NEAR(sample.q_ned_body_xyzw[3], 0.7071, 1e-3);
  EXPECT_NEAR(sample.angular_rate_body_rad_s[1], -0.2, 1e-3);
  EXPECT_NEAR(sample.accel_body_m_s2[2], -9.81, 1e-2);
}

TEST_F(DroneCanVcan, CandumpRecordsOurRawCommandInTheLogFormatWeRead) {
  // candump as the real tool on the bus: the RawCommand frames it logs (-L) parse with our
  // reader and decode to the command we sent.
  std::FILE* dump = ::popen(("candump -L -n 1 -T 5000 " + vmEnv("SSL_VM_CAN") +
                             ",00040600:00FFFF00")  // data type 1030 in bits 8..23
                                .c_str(),
                            "r");
  ASSERT_NE(dump, nullptr);
  dc::msg::RawCommand cmd;
  cmd.count = 3;
  cmd.cmd = {100, -200, 300};
  std::string out;
  bool eof = false;
  for (int i = 0; i < 300 && !eof; ++i) {
    ASSERT_EQ(vehicle_->publish(cmd, 8, monoNs()), IoResult::kOk);
    pollfd p{::fileno(dump), POLLIN, 0};
    while (::poll(&p, 1, 10) == 1) {
      char buf[256];
      const ssize_t n = ::read(::fileno(dump), buf, sizeof buf);
      if (n <= 0) {
        eof = true;
        break;
      }
      out.append(buf, static_cast<std::size_t>(n));
    }
  }
  EXPECT_EQ(::pclose(dump), 0);
  ASSERT_TRUE(eof);
  while (!out.empty() && out.back() == '\n') out.pop_back();
  auto rec = hal::parseCandumpLine(out, 1);
  ASSERT_TRUE(rec.ok()) << rec.error().message << ": " << out;
  EXPECT_EQ(rec->ifaceView(), vmEnv("SSL_VM_CAN"));
  dc::TransferReceiver rx;
  ASSERT_TRUE(rx.accept(dc::msg::RawCommand::kType));
  dc::RxTransfer t;
  ASSERT_TRUE(rx.push(rec->frame, t)) << out;
  dc::msg::RawCommand decoded;
  ASSERT_TRUE(dc::msg::RawCommand::decode(t.payload, decoded));
  ASSERT_EQ(decoded.count, 3u);
  EXPECT_EQ(decoded.cmd[0], 100);
  EXPECT_EQ(decoded.cmd[1], -200);
  EXPECT_EQ(decoded.cmd[2], 300);
  EXPECT_EQ(t.source_node_id, kVehicleNode);
}

}  // namespace
}  // namespace ssl::drivers
