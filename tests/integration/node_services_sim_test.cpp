// The DroneCAN node services through the whole service on the simulator: a tool on the
// vehicle's bus (a node of its own, as the DroneCAN GUI tool would be) reads the node, tunes
// the stand-off live while the vehicle holds it, is refused a contact threshold while armed,
// saves the tuning (written by the telemetry thread's slow step), and hears the state changes
// as LogMessages. Judged on the simulator's truth and on the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "config/tuning_file.hpp"
#include "hal/dronecan/msg/get_node_info.hpp"
#include "hal/dronecan/msg/log_message.hpp"
#include "hal/dronecan/msg/param_execute_opcode.hpp"
#include "hal/dronecan/msg/param_get_set.hpp"
#include "hal/dronecan/transfer_encoder.hpp"
#include "hal/dronecan/transfer_receiver.hpp"
#include "hal/mock/mock_gpio.hpp"
#include "homing_service.hpp"
#include "service_runner.hpp"
#include "sim/hal/sim_hal.hpp"
#include "sim_io/sim_yaml.hpp"
#include "sim_params.hpp"

namespace ssl::auv_homing {
namespace {

namespace dc = hal::dronecan;
namespace msg = hal::dronecan::msg;
using control::TunableParam;

constexpr std::uint8_t kOurs = 1;
constexpr std::uint8_t kTool = 126;

// The tool: encodes requests onto its own endpoint of the simulated bus, collects what
// comes back (responses addressed to it, LogMessages).
class Tool {
 public:
  explicit Tool(hal::CanBus& bus) : bus_(bus) {
    rx_.setLocalNodeId(kTool);
    for (const dc::ServiceType& t :
         {msg::GetNodeInfo::kType, msg::ParamGetSet::kType, msg::ParamExecuteOpcode::kType}) {
      EXPECT_TRUE(rx_.acceptResponses(t));
    }
    EXPECT_TRUE(rx_.accept(msg::LogMessage::kType));
  }

  template <typename Request>
  void send(const dc::ServiceType& type, const Request& q, std::int64_t now_ns) {
    std::array<std::uint8_t, 256> payload{};
    const std::size_t n = q.encode(payload);
    ASSERT_NE(n, dc::kEncodeError);
    std::array<hal::CanFrame, 40> frames{};
    const dc::ServiceHeader h{24, type.id, type.signature, kTool, kOurs, true, tid_};
    tid_ = static_cast<std::uint8_t>((tid_ + 1) % 32);
    const std::size_t k = dc::encodeServiceTransfer(
        h, std::span<const std::uint8_t>(payload.data(), n), frames, now_ns);
    ASSERT_GT(k, 0u);
    for (std::size_t i = 0; i < k; ++i) ASSERT_EQ(bus_.send(frames[i]), hal::IoResult::kOk);
  }

  // Drains the endpoint: responses by service id (the last one), log texts in order.
  void poll() {
    hal::CanFrame f;
    while (bus_.receive(f) == hal::IoResult::kOk) {
      dc::RxTransfer t;
      if (!rx_.push(f, t)) continue;
      if (t.kind == dc::TransferKind::kResponse) {
        responses_[t.data_type_id] = std::vector<std::uint8_t>(t.payload.begin(), t.payload.end());
      } else if (t.data_type_id == msg::LogMessage::kType.id) {
        msg::LogMessage m;
        if (msg::LogMessage::decode(t.payload, m)) logs.emplace_back(m.textView());
      }
    }
  }

  // The response of service `id` received since the last take, if any.
  std::optional<std::vector<std::uint8_t>> take(std::uint16_t id) {
    auto it = responses_.find(id);
    if (it == responses_.end()) return std::nullopt;
    std::vector<std::uint8_t> v = std::move(it->second);
    responses_.erase(it);
    return v;
  }

  std::vector<std::string> logs;

 private:
  hal::CanBus& bus_;
  dc::TransferReceiver rx_;
  std::map<std::uint16_t, std::vector<std::uint8_t>> responses_;
  std::uint8_t tid_ = 0;
};

msg::ParamGetSetRequest setRequest(std::string_view name, const msg::ParamValue& v) {
  msg::ParamGetSetRequest q;
  EXPECT_TRUE(q.setName(name));
  q.value = v;
  return q;
}

TEST(NodeServicesSim, ATooTunesTheStandoffLiveIsRefusedTheContactAndSaves) {
  auto cfg = sim_io::loadSimConfig(SSL_SOURCE_DIR "/sim/config/starbug.yaml",
                                   SSL_SOURCE_DIR "/tests/integration/worlds/facing.yaml");
  ASSERT_TRUE(cfg) << cfg.error().message;
  auto w = sim::SimWorld::create(*cfg, 1);
  ASSERT_TRUE(w) << w.error().message;
  sim::SimWorld world = std::move(w).value();
  sim::SimTimeClock clock(world);
  sim::SimNodesConfig nodes;
  sim::SimHal hal(world, clock, nodes);
  hal::CanBus* tool_bus = hal.network().addNodeBus();
  ASSERT_NE(tool_bus, nullptr);
  Tool tool(*tool_bus);

  ServiceParams params;
  ASSERT_TRUE(applySimVehicle(*cfg, nodes, params));
  params.can.node.node_id = kOurs;
  params.controller.home.standoff_m = 2.0;
  params.controller.failsafe.esc_timeout_s = 1.0;
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / "ssl_node_services_sim_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  params.can.params_file = (dir / "params.yaml").string();
  const int configured_adc = params.controller.docked.collision_threshold_adc;
  hal::mock::MockGpioInput kill(0, false);
  hal::mock::MockGpioInput leak(0, false);
  const ServiceIo io{&hal.camera(), &hal.canBus(), &kill, &leak, nullptr};
  auto s = HomingService::create(params, io, clock.nowNs());
  ASSERT_TRUE(s) << s.error().message;
  HomingService& service = **s;

  // The schedule, in simulated seconds: HOME on 2 m by ~4 s (this world), the stand-off to
  // 3 m at 10 s, the contact threshold at 11 s (armed: refused), SAVE at 30 s.
  std::optional<std::vector<std::uint8_t>> info, standoff, threshold, saved;
  std::vector<double> range_at_2, range_at_3;  // the true horizontal range, while held
  bool sent_info = false, sent_standoff = false, sent_threshold = false, sent_save = false;
  RunOptions ro;
  ro.control_rate_hz = 20.0;
  ro.duration_ns = 34'000'000'000;
  std::atomic<bool> stop{false};
  runLockstep(
      service, clock,
      [&](std::int64_t dt) {
        hal.advance(dt);
        const std::int64_t now = clock.nowNs();
        const double t = 1e-9 * static_cast<double>(now);
        tool.poll();
        if (!sent_info && t >= 1.0) {
          tool.send(msg::GetNodeInfo::kType, msg::GetNodeInfoRequest{}, now);
          sent_info = true;
        }
        if (!sent_standoff && t >= 10.0) {
          tool.send(msg::ParamGetSet::kType,
                    setRequest("controller.home.standoff_m", msg::ParamValue::ofReal(3.0f)), now);
          sent_standoff = true;
        }
        if (!sent_threshold && t >= 11.0) {
          tool.send(msg::ParamGetSet::kType,
                    setRequest("controller.docked.collision_threshold_adc",
                               msg::ParamValue::ofInteger(configured_adc + 100)),
                    now);
          sent_threshold = true;
        }
        if (!sent_save && t >= 30.0) {
          tool.send(msg::ParamExecuteOpcode::kType, msg::ParamExecuteOpcodeRequest{}, now);
          sent_save = true;
        }
        if (!info) info = tool.take(msg::GetNodeInfo::kType.id);
        if (sent_standoff && !standoff) standoff = tool.take(msg::ParamGetSet::kType.id);
        if (sent_threshold && !threshold) threshold = tool.take(msg::ParamGetSet::kType.id);
        if (sent_save && !saved) saved = tool.take(msg::ParamExecuteOpcode::kType.id);
        const Eigen::Vector3d p = world.truth().target_in_body_m;
        const double range = std::hypot(p.x(), p.y());
        if (t >= 7.0 && t < 10.0) range_at_2.push_back(range);
        if (t >= 25.0 && t < 30.0) range_at_3.push_back(range);
      },
      ro, stop);

  ASSERT_TRUE(info.has_value()) << "no GetNodeInfo response";
  msg::GetNodeInfoResponse ni;
  ASSERT_TRUE(msg::GetNodeInfoResponse::decode(*info, ni));
  EXPECT_EQ(ni.nameView(), "org.sslhoming.auv_homing");
  EXPECT_EQ(ni.status.mode, msg::NodeMode::kOperational);

  ASSERT_TRUE(standoff.has_value()) << "no response to the stand-off write";
  msg::ParamGetSetResponse r;
  ASSERT_TRUE(msg::ParamGetSetResponse::decode(*standoff, r));
  EXPECT_FLOAT_EQ(r.value.real_value, 3.0f);
  EXPECT_FLOAT_EQ(r.default_value.real_value, 2.0f);
  ASSERT_TRUE(threshold.has_value()) << "no response to the threshold write";
  ASSERT_TRUE(msg::ParamGetSetResponse::decode(*threshold, r));
  EXPECT_EQ(r.value.integer_value, configured_adc) << "changed while armed";

  // What the vehicle did: held ~2 m, then ~3 m after the live change.
  ASSERT_FALSE(range_at_2.empty());
  ASSERT_FALSE(range_at_3.empty());
  double mean2 = 0.0, mean3 = 0.0;
  for (double x : range_at_2) mean2 += x / static_cast<double>(range_at_2.size());
  for (double x : range_at_3) mean3 += x / static_cast<double>(range_at_3.size());
  std::printf("[node services] true range held: %.2f m before, %.2f m after the live change\n",
              mean2, mean3);
  EXPECT_NEAR(mean3 - mean2, 1.0, 0.3);

  // SAVE was answered once the slow step had written the file; the file reads back.
  ASSERT_TRUE(saved.has_value()) << "no response to SAVE";
  msg::ParamExecuteOpcodeResponse sr;
  ASSERT_TRUE(msg::ParamExecuteOpcodeResponse::decode(*saved, sr));
  EXPECT_TRUE(sr.ok);
  Result<config::TuningValues> file =
      config::readTuningFile(params.can.params_file, params.controller);
  ASSERT_TRUE(file) << file.error().message;
  EXPECT_TRUE(file->present[static_cast<std::size_t>(TunableParam::kStandoff)]);
  EXPECT_DOUBLE_EQ(file->value[static_cast<std::size_t>(TunableParam::kStandoff)], 3.0);
  EXPECT_DOUBLE_EQ(file->value[static_cast<std::size_t>(TunableParam::kCollisionThreshold)],
                   configured_adc);

  // The log the tool heard: the states, the write, the refusal, the save.
  auto heard = [&](std::string_view text) {
    return std::find(tool.logs.begin(), tool.logs.end(), text) != tool.logs.end();
  };
  EXPECT_TRUE(heard("state ALIGN -> HOME"));
  EXPECT_TRUE(heard("param controller.home.standoff_m = 3"));
  EXPECT_TRUE(
      heard("param controller.docked.collision_threshold_adc refused: armed, not safe live"));
  EXPECT_TRUE(heard("params saved"));
  for (const std::string& l : tool.logs) std::printf("  log: %s\n", l.c_str());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ssl::auv_homing
