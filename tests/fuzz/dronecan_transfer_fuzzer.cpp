// Fuzz target: DroneCAN transfer reassembly (TransferReceiver) and the decoders behind it.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "fuzz_check.hpp"
#include "hal/can_frame.hpp"
#include "hal/dronecan/can_id.hpp"
#include "hal/dronecan/msg/ahrs_solution.hpp"
#include "hal/dronecan/msg/esc_status.hpp"
#include "hal/dronecan/msg/key_value.hpp"
#include "hal/dronecan/msg/node_status.hpp"
#include "hal/dronecan/msg/raw_command.hpp"
#include "hal/dronecan/msg/raw_imu.hpp"
#include "hal/dronecan/msg/static_pressure.hpp"
#include "hal/dronecan/msg/static_temperature.hpp"
#include "hal/dronecan/transfer_encoder.hpp"
#include "hal/dronecan/transfer_receiver.hpp"

namespace {

namespace dc = ssl::hal::dronecan;
using ssl::hal::CanFrame;

// The input is a bus trace, one 14-byte record per frame:
//   [0..3] CAN id, little-endian (29 bits used)
//   [4]    low nibble: dlc (0..15: a driver's 9..15 must be refused, not read past the data);
//          bit 4: 11-bit frame, bit 5: RTR, bit 6: error frame
//   [5..12] data bytes (those past dlc are zeroed, as CanFrame requires)
//   [13]   time since the previous frame, signed, in 10 ms steps (+-1.27 s: the 2 s
//          transfer-id timeout is crossed in two steps; time may also run backwards)
constexpr std::size_t kRecordBytes = 14;

const std::array<const dc::DataType*, 8> kTypes = {
    &dc::msg::AhrsSolution::kType,   &dc::msg::RawImu::kType,           &dc::msg::EscStatus::kType,
    &dc::msg::RawCommand::kType,     &dc::msg::NodeStatus::kType,       &dc::msg::KeyValue::kType,
    &dc::msg::StaticPressure::kType, &dc::msg::StaticTemperature::kType};

template <typename Msg>
bool decodes(std::span<const std::uint8_t> payload) {
  Msg m;
  return Msg::decode(payload, m);
}

// Hands a completed transfer to its decoder, as the vehicle devices do.
void decode(const dc::RxTransfer& t) {
  switch (t.data_type_id) {
    case dc::msg::AhrsSolution::kType.id:
      (void)decodes<dc::msg::AhrsSolution>(t.payload);
      break;
    case dc::msg::RawImu::kType.id:
      (void)decodes<dc::msg::RawImu>(t.payload);
      break;
    case dc::msg::EscStatus::kType.id:
      (void)decodes<dc::msg::EscStatus>(t.payload);
      break;
    case dc::msg::RawCommand::kType.id:
      (void)decodes<dc::msg::RawCommand>(t.payload);
      break;
    case dc::msg::NodeStatus::kType.id:
      (void)decodes<dc::msg::NodeStatus>(t.payload);
      break;
    case dc::msg::KeyValue::kType.id:
      (void)decodes<dc::msg::KeyValue>(t.payload);
      break;
    case dc::msg::StaticPressure::kType.id:
      (void)decodes<dc::msg::StaticPressure>(t.payload);
      break;
    case dc::msg::StaticTemperature::kType.id:
      (void)decodes<dc::msg::StaticTemperature>(t.payload);
      break;
    default:
      FUZZ_CHECK(false);  // the receiver delivered a type nobody accepted
  }
}

// The transfer, sent again by our encoder to a fresh receiver, comes out identical.
void checkReencodes(const dc::RxTransfer& t, const dc::DataType& type) {
  if (t.kind != dc::TransferKind::kMessage) return;  // the encoder sends no anonymous ones
  const dc::MessageHeader header{t.priority, t.data_type_id, type.signature, t.source_node_id,
                                 t.transfer_id};
  std::array<CanFrame, dc::framesForPayload(dc::TransferReceiver::kMaxPayloadBytes)> frames{};
  const std::size_t n = dc::encodeTransfer(header, t.payload, frames, t.t_ns);
  FUZZ_CHECK(n == dc::framesForPayload(t.payload.size()));
  dc::TransferReceiver rx;
  FUZZ_CHECK(rx.accept(type));
  dc::RxTransfer got;
  for (std::size_t i = 0; i < n; ++i) FUZZ_CHECK(rx.push(frames[i], got) == (i + 1 == n));
  FUZZ_CHECK(got.data_type_id == t.data_type_id && got.source_node_id == t.source_node_id);
  FUZZ_CHECK(got.transfer_id == t.transfer_id && got.priority == t.priority);
  FUZZ_CHECK(
      std::equal(got.payload.begin(), got.payload.end(), t.payload.begin(), t.payload.end()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dc::TransferReceiver rx;
  for (const dc::DataType* type : kTypes) FUZZ_CHECK(rx.accept(*type));
  std::int64_t t_ns = 1'000'000'000;
  for (std::size_t off = 0; off + kRecordBytes <= size; off += kRecordBytes) {
    const std::uint8_t* r = data + off;
    CanFrame f;
    f.id = static_cast<std::uint32_t>(r[0]) | static_cast<std::uint32_t>(r[1]) << 8 |
           static_cast<std::uint32_t>(r[2]) << 16 | static_cast<std::uint32_t>(r[3]) << 24;
    const bool standard = (r[4] & 0x10u) != 0;
    f.id &= standard ? CanFrame::kStdIdMask : CanFrame::kExtIdMask;
    f.flags = static_cast<std::uint8_t>((standard ? 0 : CanFrame::kFlagExtended) |
                                        ((r[4] & 0x20u) != 0 ? CanFrame::kFlagRtr : 0) |
                                        ((r[4] & 0x40u) != 0 ? CanFrame::kFlagError : 0));
    f.dlc = static_cast<std::uint8_t>(r[4] & 0x0Fu);
    for (std::size_t i = 0; i < CanFrame::kMaxDlc && i < f.dlc; ++i) f.data[i] = r[5 + i];
    t_ns += static_cast<std::int64_t>(static_cast<std::int8_t>(r[13])) * 10'000'000;
    f.timestamp_ns = t_ns;

    dc::RxTransfer t;
    if (rx.push(f, t)) {
      const dc::DataType* type = rx.findType(t.data_type_id);
      FUZZ_CHECK(type != nullptr);
      FUZZ_CHECK(t.payload.size() <= type->max_payload_bytes);
      FUZZ_CHECK(t.source_node_id <= dc::kMaxNodeId && t.priority <= dc::kMaxPriority);
      FUZZ_CHECK(t.transfer_id < 32);
      decode(t);
      checkReencodes(t, *type);
    }
    // Every frame is in exactly one counter (transfer_receiver.hpp).
    const dc::RxCounters& c = rx.counters();
    FUZZ_CHECK(c.frames == c.transfers + c.in_progress_frames + c.ignored_foreign + c.ignored_type +
                               c.ignored_service + c.rejectedFrames());
  }
  return 0;
}
