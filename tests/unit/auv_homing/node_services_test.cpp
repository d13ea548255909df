// NodeServices on a mock bus, seen from a DroneCAN client (what the GUI tool does): node info,
// the parameter table by index and by name, writes while armed and disarmed, out of range and
// of the wrong type, SAVE deferred to the slow thread, RestartNode's guards, LogMessages.
#include "node_services.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "hal/dronecan/can_id.hpp"
#include "hal/dronecan/msg/get_node_info.hpp"
#include "hal/dronecan/msg/log_message.hpp"
#include "hal/dronecan/msg/param_execute_opcode.hpp"
#include "hal/dronecan/msg/param_get_set.hpp"
#include "hal/dronecan/msg/restart_node.hpp"
#include "hal/dronecan/transfer_encoder.hpp"
#include "hal/dronecan/transfer_receiver.hpp"
#include "hal/mock/mock_can_bus.hpp"
#include "node_identity.hpp"

namespace ssl::auv_homing {
namespace {

namespace dc = hal::dronecan;
namespace msg = hal::dronecan::msg;
using control::TunableParam;
using hal::CanFrame;
using hal::ManualClock;

constexpr std::uint8_t kOurs = 1;
constexpr std::uint8_t kTool = 127;

control::ControllerConfig standoffMission() {
  control::ControllerConfig c;
  c.home.standoff_m = 2.0;
  c.yaw_pid.kp = 2.0;
  c.docked.collision_threshold_adc = 300;
  return c;
}

// The node, its services and a client on the same wire.
class NodeServicesTest : public ::testing::Test {
 protected:
  NodeServicesTest() {
    identity_.software_major = 1;
    identity_.software_minor = 4;
    identity_.vcs_commit = 0xDEADBEEF;
    identity_.has_vcs_commit = true;
    identity_.unique_id[0] = 0xAB;
    identity_.unique_id[15] = 0xCD;
    rebuild(standoffMission(), {}, true);
  }

  void rebuild(const control::ControllerConfig& c, const config::TuningValues& tuning,
               bool can_save) {
    services_.reset();
    node_.emplace(bus_, dc::NodeConfig{.node_id = kOurs});
    services_.emplace(*node_, c, tuning, identity_, can_save, changes_, save_);
    ASSERT_TRUE(services_->serveAll());
    client_.emplace();
    client_->setLocalNodeId(kTool);
    for (const dc::ServiceType& t : {msg::GetNodeInfo::kType, msg::RestartNode::kType,
                                     msg::ParamGetSet::kType, msg::ParamExecuteOpcode::kType}) {
      ASSERT_TRUE(client_->acceptResponses(t));
    }
    ASSERT_TRUE(client_->accept(msg::LogMessage::kType));
  }

  // Sends a request and polls the node once; the payload of the response, if one came.
  template <typename Request>
  std::optional<std::vector<std::uint8_t>> call(const dc::ServiceType& type, const Request& q) {
    std::array<std::uint8_t, 256> payload{};
    const std::size_t n = q.encode(payload);
    EXPECT_NE(n, dc::kEncodeError);
    std::array<CanFrame, 40> frames{};
    const auto tid = static_cast<std::uint8_t>(tid_++ % 32);
    const dc::ServiceHeader h{20, type.id, type.signature, kTool, kOurs, true, tid};
    const std::size_t k =
        dc::encodeServiceTransfer(h, std::span<const std::uint8_t>(payload.data(), n), frames);
    EXPECT_GT(k, 0u);
    for (std::size_t i = 0; i < k; ++i) bus_.queueRx(frames[i]);
    (void)node_->poll(now_ns_);
    services_->step(now_ns_);
    return collect(type);
  }

  // The response of `type` among the frames sent since the last look; LogMessages are kept.
  std::optional<std::vector<std::uint8_t>> collect(const dc::ServiceType& type) {
    std::optional<std::vector<std::uint8_t>> response;
    for (const CanFrame& f : bus_.sent()) {
      dc::RxTransfer t;
      if (!client_->push(f, t)) continue;
      if (t.kind == dc::TransferKind::kResponse && t.data_type_id == type.id) {
        response.emplace(t.payload.begin(), t.payload.end());
      } else if (t.data_type_id == msg::LogMessage::kType.id) {
        msg::LogMessage m;
        EXPECT_TRUE(msg::LogMessage::decode(t.payload, m));
        logs_.emplace_back(m.textView());
      }
    }
    bus_.clearSent();
    return response;
  }

  msg::ParamGetSetResponse getSet(const msg::ParamGetSetRequest& q) {
    const auto bytes = call(msg::ParamGetSet::kType, q);
    msg::ParamGetSetResponse r;
    EXPECT_TRUE(bytes.has_value());
    if (bytes) {
      EXPECT_TRUE(msg::ParamGetSetResponse::decode(*bytes, r));
    }
    return r;
  }
  msg::ParamGetSetResponse setByName(std::string_view name, const msg::ParamValue& v) {
    msg::ParamGetSetRequest q;
    EXPECT_TRUE(q.setName(name));
    q.value = v;
    return getSet(q);
  }

  ManualClock clock_;
  hal::mock::MockCanBus bus_{clock_};
  NodeIdentity identity_;
  TuningRing changes_;
  ParamSaveChannel save_;
  std::optional<dc::DroneCanNode> node_;
  std::optional<NodeServices> services_;
  std::optional<dc::TransferReceiver> client_;
  std::vector<std::string> logs_;
  std::uint8_t tid_ = 0;
  std::int64_t now_ns_ = 5'000'000'000;
};

TEST_F(NodeServicesTest, GetNodeInfoSaysWhoWeAre) {
  (void)node_->poll(0);  // the node's uptime counts from its first poll
  services_->setArmed(false);
  const auto bytes = call(msg::GetNodeInfo::kType, msg::GetNodeInfoRequest{});
  ASSERT_TRUE(bytes.has_value());
  msg::GetNodeInfoResponse r;
  ASSERT_TRUE(msg::GetNodeInfoResponse::decode(*bytes, r));
  EXPECT_EQ(r.nameView(), "org.sslhoming.auv_homing");
  EXPECT_EQ(r.software_version.major, 1);
  EXPECT_EQ(r.software_version.minor, 4);
  EXPECT_EQ(r.software_version.optional_field_flags,
            msg::SoftwareVersion::kOptionalFieldFlagVcsCommit);
  EXPECT_EQ(r.software_version.vcs_commit, 0xDEADBEEFu);
  EXPECT_EQ(r.hardware_version.unique_id[0], 0xAB);
  EXPECT_EQ(r.hardware_version.unique_id[15], 0xCD);
  EXPECT_EQ(r.status.uptime_sec, 5u);
}

// The GUI tool reads the table by index until it gets an empty name: every parameter once,
// then the end.
TEST_F(NodeServicesTest, TheTableIsReadByIndexThenByName) {
  std::vector<std::string> names;
  for (std::uint16_t i = 0; i < 64; ++i) {
    msg::ParamGetSetRequest q;
    q.index = i;
    const msg::ParamGetSetResponse r = getSet(q);
    if (r.name_length == 0) {
      EXPECT_EQ(r.value.tag, msg::ParamValue::Tag::kEmpty);
      break;
    }
    names.emplace_back(r.nameView());
  }
  EXPECT_EQ(names.size(), control::kTunableCount);  // a stand-off mission has all of them
  EXPECT_EQ(names.front(), "controller.yaw_pid.kp");
  const msg::ParamGetSetResponse kp = setByName("controller.yaw_pid.kp", {});
  ASSERT_EQ(kp.value.tag, msg::ParamValue::Tag::kReal);
  EXPECT_FLOAT_EQ(kp.value.real_value, 2.0f);
  EXPECT_FLOAT_EQ(kp.default_value.real_value, 2.0f);
  EXPECT_FLOAT_EQ(kp.max_value.real_value, 8.0f);  // 4 x the configured gain
  EXPECT_FLOAT_EQ(kp.min_value.real_value, 0.0f);
  const msg::ParamGetSetResponse adc = setByName("controller.docked.collision_threshold_adc", {});
  ASSERT_EQ(adc.value.tag, msg::ParamValue::Tag::kInteger);
  EXPECT_EQ(adc.value.integer_value, 300);
  EXPECT_EQ(setByName("controller.failsafe.max_depth_m", {}).name_length, 0u);
  EXPECT_EQ(setByName("yaw_pid.kp", {}).name_length, 0u);  // the full name or nothing
  EXPECT_EQ(services_->counters().unknown, 3u);            // the end of the table, two names
  EXPECT_TRUE(logs_.empty());                              // reads are not logged
}

TEST_F(NodeServicesTest, ADockingMissionHasNoStandoffToTune) {
  control::ControllerConfig dock = standoffMission();
  dock.home.standoff_m = 0.0;
  rebuild(dock, {}, true);
  EXPECT_EQ(setByName("controller.home.standoff_m", {}).name_length, 0u);
}

TEST_F(NodeServicesTest, ArmedOnlySafeLiveParametersChange) {
  services_->setArmed(true);
  msg::ParamGetSetResponse r = setByName("controller.yaw_pid.kp", msg::ParamValue::ofReal(3.0f));
  EXPECT_FLOAT_EQ(r.value.real_value, 3.0f);
  TuningChange c;
  ASSERT_TRUE(changes_.tryPop(&c));
  EXPECT_EQ(c.param, TunableParam::kYawKp);
  EXPECT_DOUBLE_EQ(c.value, 3.0);
  // Not safe live: refused, the response says the value it still has, the log says why.
  r = setByName("controller.docked.collision_threshold_adc", msg::ParamValue::ofInteger(500));
  EXPECT_EQ(r.value.integer_value, 300);
  EXPECT_FALSE(changes_.tryPop(&c));
  EXPECT_EQ(services_->counters().refused_armed, 1u);
  ASSERT_EQ(logs_.size(), 2u);
  EXPECT_EQ(logs_[0], "param controller.yaw_pid.kp = 3");
  EXPECT_EQ(logs_[1],
            "param controller.docked.collision_threshold_adc refused: armed, not safe live");
  // Disarmed, it changes; an integral real is taken for an integer.
  services_->setArmed(false);
  r = setByName("controller.docked.collision_threshold_adc", msg::ParamValue::ofReal(450.0f));
  EXPECT_EQ(r.value.integer_value, 450);
  ASSERT_TRUE(changes_.tryPop(&c));
  EXPECT_DOUBLE_EQ(c.value, 450.0);
}

TEST_F(NodeServicesTest, OutOfRangeAndWrongTypesAreRefused) {
  services_->setArmed(false);
  auto kp = [&](const msg::ParamValue& v) {
    return setByName("controller.yaw_pid.kp", v).value.real_value;
  };
  EXPECT_FLOAT_EQ(kp(msg::ParamValue::ofReal(8.5f)), 2.0f);  // above 4 x 2
  EXPECT_FLOAT_EQ(kp(msg::ParamValue::ofReal(-0.1f)), 2.0f);
  EXPECT_FLOAT_EQ(kp(msg::ParamValue::ofReal(std::nanf(""))), 2.0f);
  EXPECT_FLOAT_EQ(kp(msg::ParamValue::ofBoolean(true)), 2.0f);
  msg::ParamValue text;
  ASSERT_TRUE(text.setString("7"));
  EXPECT_FLOAT_EQ(kp(text), 2.0f);
  EXPECT_EQ(setByName("controller.docked.collision_threshold_adc", msg::ParamValue::ofReal(4.5f))
                .value.integer_value,
            300);
  EXPECT_EQ(services_->counters().refused_range, 3u);
  EXPECT_EQ(services_->counters().refused_type, 3u);
  EXPECT_FLOAT_EQ(kp(msg::ParamValue::ofInteger(8)), 8.0f);  // an integer for a real: taken
  EXPECT_EQ(services_->counters().sets, 1u);
}

TEST_F(NodeServicesTest, WritesTheControllerHasNotTakenAreRefusedNotLost) {
  services_->setArmed(false);
  for (std::size_t i = 0; i < TuningRing::kCapacity; ++i) {
    (void)setByName("controller.yaw_pid.kp",
                    msg::ParamValue::ofReal(1.0f + 0.1f * static_cast<float>(i)));
  }
  const msg::ParamGetSetResponse r =
      setByName("controller.yaw_pid.kp", msg::ParamValue::ofReal(5.0f));
  EXPECT_NE(r.value.real_value, 5.0f);  // what the controller will have, not the refused one
  EXPECT_EQ(services_->counters().refused_busy, 1u);
}

// SAVE goes to the slow thread and is answered when it is done; a second one meanwhile, or
// one without a file configured, is answered not ok at once.
TEST_F(NodeServicesTest, SaveIsAnsweredWhenTheSlowThreadHasWritten) {
  services_->setArmed(false);
  (void)setByName("controller.yaw_pid.kp", msg::ParamValue::ofReal(3.5f));
  msg::ParamExecuteOpcodeRequest save;
  save.opcode = msg::ParamExecuteOpcode::kOpcodeSave;
  EXPECT_FALSE(call(msg::ParamExecuteOpcode::kType, save).has_value());  // deferred
  ASSERT_TRUE(save_.pending());
  EXPECT_EQ(save_.op(), ParamSaveChannel::Op::kSave);
  EXPECT_DOUBLE_EQ(save_.values().value[0], 3.5);
  msg::ParamExecuteOpcodeResponse r;
  auto again = call(msg::ParamExecuteOpcode::kType, save);
  ASSERT_TRUE(again.has_value());
  ASSERT_TRUE(msg::ParamExecuteOpcodeResponse::decode(*again, r));
  EXPECT_FALSE(r.ok);
  save_.complete(true);  // the slow thread
  services_->step(now_ns_);
  const auto done = collect(msg::ParamExecuteOpcode::kType);
  ASSERT_TRUE(done.has_value());
  ASSERT_TRUE(msg::ParamExecuteOpcodeResponse::decode(*done, r));
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(services_->counters().saves, 1u);
  EXPECT_EQ(logs_.back(), "params saved");
  // Without can.params_file: not ok, at once.
  rebuild(standoffMission(), {}, false);
  const auto refused = call(msg::ParamExecuteOpcode::kType, save);
  ASSERT_TRUE(refused.has_value());
  ASSERT_TRUE(msg::ParamExecuteOpcodeResponse::decode(*refused, r));
  EXPECT_FALSE(r.ok);
}

TEST_F(NodeServicesTest, RestartOnlyDisarmedAndWithTheMagicNumber) {
  msg::RestartNodeRequest q;
  q.magic_number = msg::RestartNode::kMagicNumber;
  msg::RestartNodeResponse r;
  services_->setArmed(true);
  auto bytes = call(msg::RestartNode::kType, q);
  ASSERT_TRUE(bytes && msg::RestartNodeResponse::decode(*bytes, r));
  EXPECT_FALSE(r.ok);
  services_->setArmed(false);
  q.magic_number = 0xACCE551B1F;
  bytes = call(msg::RestartNode::kType, q);
  ASSERT_TRUE(bytes && msg::RestartNodeResponse::decode(*bytes, r));
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(services_->restartRequested());
  q.magic_number = msg::RestartNode::kMagicNumber;
  bytes = call(msg::RestartNode::kType, q);
  ASSERT_TRUE(bytes && msg::RestartNodeResponse::decode(*bytes, r));
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(services_->restartRequested());
  EXPECT_EQ(services_->counters().restarts_refused, 2u);
}

TEST_F(NodeServicesTest, SavedTuningIsTheCurrentValueAndTheConfigurationTheDefault) {
  config::TuningValues tuning;
  tuning.value[static_cast<std::size_t>(TunableParam::kYawKp)] = 3.0;
  tuning.present[static_cast<std::size_t>(TunableParam::kYawKp)] = true;
  rebuild(standoffMission(), tuning, true);
  const msg::ParamGetSetResponse r = setByName("controller.yaw_pid.kp", {});
  EXPECT_FLOAT_EQ(r.value.real_value, 3.0f);
  EXPECT_FLOAT_EQ(r.default_value.real_value, 2.0f);
  EXPECT_FLOAT_EQ(r.max_value.real_value, 8.0f);  // from the configuration, not the tuning
}

TEST_F(NodeServicesTest, MalformedRequestsGetNoAnswer) {
  std::array<CanFrame, 4> frames{};
  const dc::ServiceHeader h{
      20, msg::RestartNode::kType.id, msg::RestartNode::kType.signature, kTool, kOurs, true, 0};
  const std::array<std::uint8_t, 2> short_payload{1, 2};  // RestartNode's request is 5 bytes
  ASSERT_EQ(dc::encodeServiceTransfer(h, short_payload, frames), 1u);
  bus_.queueRx(frames[0]);
  (void)node_->poll(0);
  EXPECT_FALSE(collect(msg::RestartNode::kType).has_value());
  EXPECT_EQ(node_->counters().requests_malformed, 1u);
}

TEST(NodeIdentity, VersionCommitAndMachineId) {
  const std::filesystem::path p =
      std::filesystem::path(::testing::TempDir()) / "ssl_node_identity_machine_id";
  std::ofstream(p) << "0123456789abcdefFEDCBA9876543210\n";
  const NodeIdentity id = nodeIdentity("1.4.2", "deadbeef0123", p.string());
  EXPECT_EQ(id.software_major, 1);
  EXPECT_EQ(id.software_minor, 4);
  EXPECT_TRUE(id.has_vcs_commit);
  EXPECT_EQ(id.vcs_commit, 0xDEADBEEFu);  // the first 8 hex digits: 32 bits
  EXPECT_EQ(id.unique_id[0], 0x01);
  EXPECT_EQ(id.unique_id[7], 0xEF);
  EXPECT_EQ(id.unique_id[8], 0xFE);
  EXPECT_EQ(id.unique_id[15], 0x10);
  // Malformed: unknown, never half-read.
  std::ofstream(p) << "0123456789abcdefFEDCBA987654321x\n";
  const NodeIdentity bad = nodeIdentity("x.4", "deadbee", p.string());
  EXPECT_EQ(bad.software_major, 0);
  EXPECT_EQ(bad.software_minor, 0);
  EXPECT_FALSE(bad.has_vcs_commit);
  EXPECT_EQ(bad.unique_id, (std::array<std::uint8_t, 16>{}));
  EXPECT_EQ(nodeIdentity("300.1", "", "/nonexistent").software_major, 0);
  std::filesystem::remove(p);
}

}  // namespace
}  // namespace ssl::auv_homing
