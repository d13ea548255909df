// Fuzz target: the node services (GetNodeInfo, RestartNode, param.GetSet, ExecuteOpcode) as a
// client on the bus may drive them: any request payload, armed or not, saves finishing or not.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.hpp"
#include "hal/dronecan/msg/get_node_info.hpp"
#include "hal/dronecan/msg/param_execute_opcode.hpp"
#include "hal/dronecan/msg/param_get_set.hpp"
#include "hal/dronecan/msg/restart_node.hpp"
#include "hal/dronecan/transfer_encoder.hpp"
#include "hal/dronecan/transfer_receiver.hpp"
#include "hal/mock/mock_can_bus.hpp"
#include "node_services.hpp"

namespace {

namespace dc = ssl::hal::dronecan;
namespace msg = ssl::hal::dronecan::msg;
using ssl::auv_homing::NodeServices;
using ssl::auv_homing::ParamSaveChannel;
using ssl::auv_homing::TuningChange;
using ssl::auv_homing::TuningRing;
using ssl::control::TunableParam;

// The input is a list of requests, each:
//   [0] bits 0-1: service (GetNodeInfo, RestartNode, GetSet, ExecuteOpcode); bit 2: armed
//       during this request; bit 3: the slow thread finishes a pending save (bit 4: ok);
//       bit 5: the controller takes the tuning changes waiting
//   [1] payload length n (mod 224, GetSet's longest request)
//   [2..2+n) the payload, as the client serialized it (anything)
const std::array<const dc::ServiceType*, 4> kServices = {
    &msg::GetNodeInfo::kType, &msg::RestartNode::kType, &msg::ParamGetSet::kType,
    &msg::ParamExecuteOpcode::kType};

constexpr std::uint8_t kOurs = 1;
constexpr std::uint8_t kClient = 127;

ssl::control::ControllerConfig configured() {
  ssl::control::ControllerConfig c;
  c.home.standoff_m = 2.0;
  return c;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ssl::hal::ManualClock clock;
  ssl::hal::mock::MockCanBus bus(clock);
  dc::DroneCanNode node(bus, {.node_id = kOurs});
  TuningRing changes;
  ParamSaveChannel save;
  const ssl::control::ControllerConfig config = configured();
  NodeServices services(node, config, {}, {}, true, changes, save);
  FUZZ_CHECK(services.serveAll());
  dc::TransferReceiver client;
  client.setLocalNodeId(kClient);
  for (const dc::ServiceType* t : kServices) FUZZ_CHECK(client.acceptResponses(*t));

  std::int64_t now_ns = 1'000'000'000;
  std::uint8_t tid = 0;
  std::size_t off = 0;
  while (off + 2 <= size) {
    const std::uint8_t flags = data[off];
    const std::size_t n = std::min<std::size_t>(data[off + 1] % 224, size - off - 2);
    const std::span<const std::uint8_t> payload(data + off + 2, n);
    off += 2 + n;
    const bool armed = (flags & 0x04u) != 0;
    const dc::ServiceType& type = *kServices[flags & 0x03u];
    if ((flags & 0x08u) != 0 && save.pending()) save.complete((flags & 0x10u) != 0);
    if ((flags & 0x20u) != 0) {
      TuningChange c;
      while (changes.tryPop(&c)) {
        // Every change handed to the controller is within the parameter's range, and one not
        // safe live was never accepted while armed (armed is re-read below, per request).
        const ssl::control::TunableRange r =
            ssl::control::tunableRange(c.param, ssl::control::tunableValue(config, c.param));
        FUZZ_CHECK(std::isfinite(c.value) && c.value >= r.min && c.value <= r.max);
      }
    }
    services.setArmed(armed);
    std::array<double, ssl::control::kTunableCount> before{};
    for (std::size_t i = 0; i < before.size(); ++i) {
      before[i] = services.value(static_cast<TunableParam>(i));
    }

    std::array<ssl::hal::CanFrame, 40> frames{};
    const dc::ServiceHeader h{16, type.id, type.signature, kClient, kOurs, true, tid};
    tid = static_cast<std::uint8_t>((tid + 1) % 32);
    const std::size_t k = dc::encodeServiceTransfer(h, payload, frames, now_ns);
    FUZZ_CHECK(k > 0);
    for (std::size_t i = 0; i < k; ++i) bus.queueRx(frames[i]);
    now_ns += 10'000'000;
    (void)node.poll(now_ns);
    services.step(now_ns);

    for (std::size_t i = 0; i < before.size(); ++i) {
      const auto p = static_cast<TunableParam>(i);
      if (armed && !ssl::control::tunableSpec(p).safe_live)
        FUZZ_CHECK(services.value(p) == before[i]);
    }
    if (armed) FUZZ_CHECK(!services.restartRequested());
    // Every response the node sent decodes as its type's response.
    for (const ssl::hal::CanFrame& f : bus.sent()) {
      dc::RxTransfer t;
      if (!client.push(f, t)) continue;
      FUZZ_CHECK(t.kind == dc::TransferKind::kResponse);
      switch (t.data_type_id) {
        case msg::GetNodeInfo::kType.id: {
          msg::GetNodeInfoResponse r;
          FUZZ_CHECK(msg::GetNodeInfoResponse::decode(t.payload, r));
          break;
        }
        case msg::RestartNode::kType.id: {
          msg::RestartNodeResponse r;
          FUZZ_CHECK(msg::RestartNodeResponse::decode(t.payload, r));
          break;
        }
        case msg::ParamGetSet::kType.id: {
          msg::ParamGetSetResponse r;
          FUZZ_CHECK(msg::ParamGetSetResponse::decode(t.payload, r));
          break;
        }
        case msg::ParamExecuteOpcode::kType.id: {
          msg::ParamExecuteOpcodeResponse r;
          FUZZ_CHECK(msg::ParamExecuteOpcodeResponse::decode(t.payload, r));
          break;
        }
        default:
          FUZZ_CHECK(false);
      }
    }
    bus.clearSent();
  }
  return 0;
}
