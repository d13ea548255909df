// Transfer encoding: CRC prefix, 7-byte chunks, tail bytes with alternating toggle.
#include "hal/dronecan/transfer_encoder.hpp"

#include "hal/dronecan/can_id.hpp"
#include "hal/dronecan/tail_byte.hpp"
#include "hal/dronecan/transfer_crc.hpp"

namespace ssl::hal::dronecan {

namespace {

bool validNode(std::uint8_t node_id) { return node_id != 0 && node_id <= kMaxNodeId; }

std::size_t encodeFrames(std::uint32_t can_id, std::uint64_t signature, std::uint8_t transfer_id,
                         std::span<const std::uint8_t> payload, std::span<CanFrame> out,
                         std::int64_t t_ns);

}  // namespace

std::size_t encodeTransfer(const MessageHeader& header, std::span<const std::uint8_t> payload,
                           std::span<CanFrame> out, std::int64_t t_ns) {
  if (!validNode(header.source_node_id) || header.priority > kMaxPriority ||
      header.transfer_id >= kTransferIdModulo) {
    return 0;
  }
  return encodeFrames(messageCanId(header.priority, header.data_type_id, header.source_node_id),
                      header.data_type_signature, header.transfer_id, payload, out, t_ns);
}

std::size_t encodeServiceTransfer(const ServiceHeader& header,
                                  std::span<const std::uint8_t> payload, std::span<CanFrame> out,
                                  std::int64_t t_ns) {
  if (!validNode(header.source_node_id) || !validNode(header.destination_node_id) ||
      header.priority > kMaxPriority || header.transfer_id >= kTransferIdModulo) {
    return 0;
  }
  return encodeFrames(serviceCanId(header.priority, header.service_type_id, header.request,
                                   header.destination_node_id, header.source_node_id),
                      header.data_type_signature, header.transfer_id, payload, out, t_ns);
}

namespace {

std::size_t encodeFrames(std::uint32_t can_id, std::uint64_t signature, std::uint8_t transfer_id,
                         std::span<const std::uint8_t> payload, std::span<CanFrame> out,
                         std::int64_t t_ns) {
  const std::size_t n_frames = framesForPayload(payload.size());
  if (n_frames > out.size()) return 0;

  if (n_frames == 1) {
    CanFrame& f = out[0];
    f = CanFrame{};
    f.id = can_id;
    f.flags = CanFrame::kFlagExtended;
    for (const std::uint8_t b : payload) f.data[f.dlc++] = b;
    f.data[f.dlc++] = TailByte{true, true, false, transfer_id}.pack();
    f.timestamp_ns = t_ns;
    return 1;
  }

  TransferCrc crc = TransferCrc::seeded(signature);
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
    f.data[f.dlc++] = TailByte{k == 0, k + 1 == n_frames, toggle, transfer_id}.pack();
    f.timestamp_ns = t_ns;
    toggle = !toggle;
  }
  return n_frames;
}

}  // namespace

}  // namespace ssl::hal::dronecan
