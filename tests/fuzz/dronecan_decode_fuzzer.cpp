// Fuzz target: the DroneCAN message decoders (every type the vehicle receives or sends).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.hpp"
#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/msg/ahrs_solution.hpp"
#include "hal/dronecan/msg/esc_status.hpp"
#include "hal/dronecan/msg/get_node_info.hpp"
#include "hal/dronecan/msg/key_value.hpp"
#include "hal/dronecan/msg/log_message.hpp"
#include "hal/dronecan/msg/node_id_allocation.hpp"
#include "hal/dronecan/msg/node_status.hpp"
#include "hal/dronecan/msg/param_execute_opcode.hpp"
#include "hal/dronecan/msg/param_get_set.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/msg/raw_imu.hpp"
#include "hal/dronecan/msg/restart_node.hpp"
#include "hal/dronecan/msg/static_pressure.hpp"
#include "hal/dronecan/msg/static_temperature.hpp"

namespace {

namespace dc = ssl::hal::dronecan;

// Whatever decode() accepts, encode() can write again within the type's maximum length, and
// from then on the bytes are a fixed point: decode(encode(m)) re-encodes to the same bytes.
// (The first pass may change the bytes: padding and void bits are zeroed, NaN payloads
// canonicalised, out-of-range values saturated.)
// `max_bytes`: the type's longest form (a service's request and response have their own).
template <typename Msg>
void roundTrip(std::span<const std::uint8_t> payload, std::size_t max_bytes) {
  Msg m;
  if (!Msg::decode(payload, m)) return;
  FUZZ_CHECK(payload.size() <= max_bytes);  // nothing longer than the longest is accepted
  std::array<std::uint8_t, 512> first{};
  const std::size_t n1 = m.encode(first);
  FUZZ_CHECK(n1 != dc::kEncodeError);
  FUZZ_CHECK(n1 <= max_bytes);
  Msg again;
  FUZZ_CHECK(Msg::decode(std::span<const std::uint8_t>(first.data(), n1), again));
  std::array<std::uint8_t, 512> second{};
  const std::size_t n2 = again.encode(second);
  FUZZ_CHECK(n2 == n1);
  for (std::size_t i = 0; i < n1; ++i) FUZZ_CHECK(first[i] == second[i]);
}

template <typename Msg>
void roundTrip(std::span<const std::uint8_t> payload) {
  roundTrip<Msg>(payload, Msg::kType.max_payload_bytes);
}

}  // namespace

// The payload is handed to every decoder: most refuse it (length), the rest must agree with
// their encoder.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> payload(data, size);
  roundTrip<dc::msg::AhrsSolution>(payload);
  roundTrip<dc::msg::RawImu>(payload);
  roundTrip<dc::msg::EscStatus>(payload);
  roundTrip<dc::msg::RawCommand>(payload);
  roundTrip<dc::msg::NodeStatus>(payload);
  roundTrip<dc::msg::KeyValue>(payload);
  roundTrip<dc::msg::StaticPressure>(payload);
  roundTrip<dc::msg::StaticTemperature>(payload);
  roundTrip<dc::msg::LogMessage>(payload);
  roundTrip<dc::msg::NodeIdAllocation>(payload);
  using dc::msg::GetNodeInfo;
  using dc::msg::ParamExecuteOpcode;
  using dc::msg::ParamGetSet;
  using dc::msg::RestartNode;
  roundTrip<dc::msg::GetNodeInfoRequest>(payload, GetNodeInfo::kType.max_request_bytes);
  roundTrip<dc::msg::GetNodeInfoResponse>(payload, GetNodeInfo::kType.max_response_bytes);
  roundTrip<dc::msg::RestartNodeRequest>(payload, RestartNode::kType.max_request_bytes);
  roundTrip<dc::msg::RestartNodeResponse>(payload, RestartNode::kType.max_response_bytes);
  roundTrip<dc::msg::ParamGetSetRequest>(payload, ParamGetSet::kType.max_request_bytes);
  roundTrip<dc::msg::ParamGetSetResponse>(payload, ParamGetSet::kType.max_response_bytes);
  roundTrip<dc::msg::ParamExecuteOpcodeRequest>(payload,
                                                ParamExecuteOpcode::kType.max_request_bytes);
  roundTrip<dc::msg::ParamExecuteOpcodeResponse>(payload,
                                                 ParamExecuteOpcode::kType.max_response_bytes);
  return 0;
}
