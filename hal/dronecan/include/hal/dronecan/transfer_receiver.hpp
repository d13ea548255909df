// TransferReceiver: reassembles DroneCAN transfers from CAN frames, in fixed memory.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/can_frame.hpp"
#include "hal/dronecan/can_id.hpp"
#include "hal/dronecan/data_type.hpp"

namespace ssl::hal::dronecan {

// One received transfer. `payload` points into the receiver and is valid until the next
// push(): the consumer decodes it at once.
struct RxTransfer {
  TransferKind kind = TransferKind::kMessage;
  std::uint16_t data_type_id = 0;
  std::uint8_t source_node_id = 0;  // 0 for anonymous transfers
  std::uint8_t priority = 0;
  std::uint8_t transfer_id = 0;
  std::int64_t t_ns = 0;  // timestamp of the transfer's first frame (CLOCK_MONOTONIC)
  std::span<const std::uint8_t> payload;
  std::uint8_t destination_node_id = 0;  // services only: our node id (last: brace inits)
};

// Every frame pushed ends up in exactly one counter: a frame that completes a transfer is
// counted in `transfers`; a frame accepted into a transfer still in progress, in
// `in_progress_frames`; every other frame in one ignored_* or error counter.
struct RxCounters {
  std::uint64_t frames = 0;              // frames pushed
  std::uint64_t transfers = 0;           // transfers completed (CRC checked) and delivered
  std::uint64_t in_progress_frames = 0;  // accepted frames of multi-frame transfers, not last
  // Not for us (not errors):
  std::uint64_t ignored_foreign = 0;  // 11-bit, RTR or error frames: other protocols
  std::uint64_t ignored_type = 0;     // data types nobody accepted
  // Service transfers for another node, or of a service (and direction) nobody accepted.
  std::uint64_t ignored_service = 0;
  // Rejected (errors of the sender or the bus):
  std::uint64_t stale = 0;  // frame of a transfer already delivered or abandoned (duplicates)
  std::uint64_t bad_transfer_id = 0;       // unexpected transfer id within a session
  std::uint64_t bad_toggle = 0;            // toggle bit out of sequence
  std::uint64_t missed_start = 0;          // continuation frame with no transfer in progress
  std::uint64_t missing_end = 0;           // a transfer abandoned because the next one started
  std::uint64_t bad_crc = 0;               // multi-frame transfer whose CRC does not match
  std::uint64_t bad_length = 0;            // empty frame, or a non-final frame not full (dlc != 8)
  std::uint64_t too_long = 0;              // payload longer than the data type's maximum
  std::uint64_t timed_out = 0;             // transfer in progress dropped after the timeout
  std::uint64_t anonymous_multiframe = 0;  // forbidden by the specification
  std::uint64_t no_session = 0;            // session table full: frame dropped

  // Frames rejected (missing_end, timed_out count abandoned transfers, not frames).
  [[nodiscard]] std::uint64_t rejectedFrames() const {
    return stale + bad_transfer_id + bad_toggle + missed_start + bad_crc + bad_length + too_long +
           anonymous_multiframe + no_session;
  }
};

class TransferReceiver {
 public:
  static constexpr std::size_t kMaxTypes = 24;
  static constexpr std::size_t kMaxServices = 8;
  static constexpr std::size_t kMaxSessions = 32;  // (kind, type, source node) triples
  // The largest transfer accepted: a GetNodeInfo response (376 bytes with a full certificate
  // and name; a client's side: the tests, a bridge). As a server the largest is a
  // param.GetSet request (223); the largest message, RawIMU, is 120. 32 sessions x 386 bytes.
  static constexpr std::size_t kMaxPayloadBytes = 384;
  // Spec 4.1 "Transfer ID timeout": a session silent this long restarts on any transfer id.
  static constexpr std::int64_t kDefaultTransferIdTimeoutNs = 2'000'000'000;

  explicit TransferReceiver(std::int64_t transfer_id_timeout_ns = kDefaultTransferIdTimeoutNs)
      : tid_timeout_ns_(transfer_id_timeout_ns) {}

  // Accepts message transfers of `type`. False if the table is full or the type's payload
  // exceeds kMaxPayloadBytes. Call at start-up.
  bool accept(const DataType& type);
  [[nodiscard]] const DataType* findType(std::uint16_t data_type_id) const;

  // Service transfers are accepted only when addressed to this node id (1..127; 0, the
  // default, accepts none): a request for another node is not ours to answer.
  void setLocalNodeId(std::uint8_t node_id) { local_node_id_ = node_id; }
  // Accepts the requests (server side) or the responses (client side) of `type`, addressed
  // to the local node. False if the table is full or the payload exceeds kMaxPayloadBytes.
  bool acceptRequests(const ServiceType& type);
  bool acceptResponses(const ServiceType& type);

  // Feeds one frame (in arrival order, timestamp_ns set). Returns true when the frame
  // completes a valid transfer, described in `out`.
  bool push(const CanFrame& frame, RxTransfer& out);

  [[nodiscard]] const RxCounters& counters() const { return counters_; }

 private:
  struct Session {
    bool used = false;
    bool initialized = false;
    bool in_progress = false;
    bool toggle = false;
    TransferKind kind = TransferKind::kMessage;
    std::uint16_t data_type_id = 0;
    std::uint8_t source_node_id = 0;
    std::uint8_t transfer_id = 0;  // the transfer id expected next
    std::uint8_t priority = 0;
    std::int64_t t_first_ns = 0;  // first frame of the current (or last) transfer
    std::int64_t t_last_ns = 0;   // last frame seen: for eviction
    std::size_t length = 0;       // bytes in buffer (CRC included)
    std::array<std::uint8_t, kMaxPayloadBytes + 2> buffer{};
  };

  struct AcceptedService {
    ServiceType type;
    bool requests = false;
    bool responses = false;
  };
  bool acceptService(const ServiceType& type, bool requests);
  // The message type, or the service type in the frame's direction seen as one, or false.
  bool lookUp(const CanIdFields& id, DataType& type);
  Session* findSession(const CanIdFields& id, std::int64_t t_ns);
  void abandon(Session& s);
  // The one place a completed transfer is described and counted.
  bool deliver(const CanIdFields& id, std::uint8_t priority, std::uint8_t transfer_id,
               std::int64_t t_ns, std::span<const std::uint8_t> payload, RxTransfer& out);

  std::int64_t tid_timeout_ns_;
  std::array<DataType, kMaxTypes> types_{};
  std::size_t n_types_ = 0;
  std::array<AcceptedService, kMaxServices> services_{};
  std::size_t n_services_ = 0;
  std::uint8_t local_node_id_ = 0;
  std::array<Session, kMaxSessions> sessions_{};
  std::array<std::uint8_t, 8> single_{};  // payload of the last single-frame transfer
  RxCounters counters_;
};

}  // namespace ssl::hal::dronecan
