// Transfer encoding: CRC prefix, 7-byte chunks, tail bytes with alternating toggle.
#include "hal/dronecan/transfer_encoder.hpp"

#include "hal/dronecan/can_id.hpp"
#include "hal/dronecan/tail_byte.hpp"
#include "hal/dronecan/transfer_crc.hpp"

namespace ssl::hal::dronecan {

std::size_t encodeTransfer(const MessageHeader& header, std::span<const std::uint8_t> payload,
                           std::span<CanFrame> out, std::int64_t t_ns) {
  if (header.source_node_id == 0 || header.source_node_id > kMaxNodeId ||
      header.priority > kMaxPriority || header.transfer_id >= kTransferIdModulo) {
    return 0;
  }
  const std::size_t n_frames = framesForPayload(payload.size());
  if (n_frames > out.size()) return 0;
  const std::uint32_t can_id =
      messageCanId(header.priority, header.data_type_id, header.source_node_id);

  if (n_frames == 1) {
    CanFrame& f = out[0];
    f = CanFrame{};
    f.id = can_id;
    f.flags = CanFrame::kFlagExtended;
    for (const std::uint8_t b : payload) f.data[f.dlc++] = b;
    f.data[f.dlc++] = TailByte{true, true, false, header.transfer_id}.pack();
    f.timestamp_ns = t_ns;
    return 1;
  }

  TransferCrc crc = TransferCrc::seeded(header.data_type_signature);
  crc.add(payload);
  // The byte stream is CRC (LSB first) then payload; index i of the stream is read lazily.
  const std::size_t stream_len = payload.size() + 2;
  auto stream_byte = [&](std::size_t i) -> std::uint8_t {
    if (i == 0) return static_cast<std::uint8_t>(crc.value() & 0xFFu);
    if (i == 1) return static_cast<std::uint8_t>(crc.value() >> 8);
    return payload[i - 2];
  };
  std::size_t pos = 0;
  bool toggle = false;
  for (std::size_t k = 0; k < n_frames; ++k) {
    CanFrame& f = out[k];
    f = CanFrame{};
    f.id = can_id;
    f.flags = CanFrame::kFlagExtended;
    while (f.dlc < kBytesPerFrame && pos < stream_len) f.data[f.dlc++] = stream_byte(pos++);
    f.data[f.dlc++] = TailByte{k == 0, k + 1 == n_frames, toggle, header.transfer_id}.pack();
    f.timestamp_ns = t_ns;
    toggle = !toggle;
  }
  return n_frames;
}

}  // namespace ssl::hal::dronecan
