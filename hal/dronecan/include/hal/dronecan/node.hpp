// DroneCanNode: our node on a CanBus: publishes messages, routes received transfers, serves
// service requests, heartbeat.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hal/can_bus.hpp"
#include "hal/dronecan/data_type.hpp"
#include "hal/dronecan/msg/node_status.hpp"
#include "hal/dronecan/transfer_receiver.hpp"

namespace ssl::hal::dronecan {

// Implemented by whatever consumes a message type (the vehicle devices, NodeMonitor).
// Called from DroneCanNode::poll(), in the caller's thread; must not block.
class TransferHandler {
 public:
  virtual ~TransferHandler() = default;
  virtual void onTransfer(const RxTransfer& transfer) = 0;
};

// Who asked: what a service response needs to reach the client (spec 4.1: the response
// carries the request's transfer id and priority, to the requester).
struct ServiceCall {
  std::uint8_t client_node_id = 0;
  std::uint8_t transfer_id = 0;
  std::uint8_t priority = 0;
  std::int64_t t_ns = 0;    // the request's first frame (its receive timestamp)
  std::int64_t now_ns = 0;  // the poll serving it
};

// What a ServiceHandler returns instead of a response length.
inline constexpr std::size_t kNoResponse = ~std::size_t{0};     // ignore the request
inline constexpr std::size_t kDeferResponse = kNoResponse - 1;  // respond() will, later

// Implemented by whatever serves a service type. Called from DroneCanNode::poll(), in the
// caller's thread; must not block: work that can (a file write) is handed to another thread
// and answered later with respond().
class ServiceHandler {
 public:
  virtual ~ServiceHandler() = default;
  // Decodes request.payload and writes the response into `response`: its length, or
  // kNoResponse (malformed: the client times out), or kDeferResponse.
  virtual std::size_t onRequest(const RxTransfer& request, const ServiceCall& call,
                                std::span<std::uint8_t> response) = 0;
};

struct NodeConfig {
  std::uint8_t node_id = 0;  // 1..125 (126, 127 are for debugging tools); from the config
  std::int64_t heartbeat_period_ns = 500'000'000;  // NodeStatus; the spec's maximum is 1 s
  std::uint8_t heartbeat_priority = 20;
  std::size_t max_frames_per_poll = 256;  // bounds the time one poll() can take
  // Service requests served per poll: bounded work per CAN period whatever a client sends;
  // the rest are dropped (counted), and the client's retry comes in a later period.
  std::size_t max_requests_per_poll = 4;
};

struct NodeCounters {
  std::uint64_t tx_transfers = 0;  // transfers whose every frame was queued
  std::uint64_t tx_frames = 0;
  std::uint64_t tx_incomplete = 0;  // transfers cut short: the bus refused a frame
  std::uint64_t tx_encode_errors = 0;
  std::uint64_t rx_bus_errors = 0;       // receive() returned kError
  std::uint64_t dispatched = 0;          // transfers handed to handlers
  std::uint64_t subscribe_failures = 0;  // subscribe() refused: a table is full (set-up bug)
  std::uint64_t requests_served = 0;     // handled (answered, deferred or ignored)
  std::uint64_t requests_dropped = 0;    // over max_requests_per_poll
  std::uint64_t requests_malformed = 0;  // the handler answered kNoResponse
  std::uint64_t responses_sent = 0;
  std::uint64_t response_errors = 0;  // a response that did not encode or reach the bus
};

class DroneCanNode {
 public:
  static constexpr std::size_t kMaxSubscriptions = 24;
  static constexpr std::size_t kMaxServices = TransferReceiver::kMaxServices;
  static constexpr std::size_t kMaxResponseBytes = 256;
  static constexpr std::size_t kMaxPublishedTypes = 16;
  static constexpr std::size_t kMaxPayloadBytes = 128;

  // `bus` must outlive the node. The node id is checked by valid().
  DroneCanNode(CanBus& bus, const NodeConfig& config);

  [[nodiscard]] bool valid() const { return config_.node_id >= 1 && config_.node_id <= 125; }
  [[nodiscard]] std::uint8_t nodeId() const { return config_.node_id; }

  // Routes transfers of `type` to `handler` (several handlers per type are allowed). False
  // when a table is full. Call at start-up; `handler` must outlive the node.
  bool subscribe(const DataType& type, TransferHandler& handler);
  // Serves the requests of `type` addressed to this node with `handler` (one per type).
  // False when the table is full or the type is served already. Call at start-up.
  bool serve(const ServiceType& type, ServiceHandler& handler);
  // Sends the response to `call` (a deferred one, or any other). kError if it does not encode.
  IoResult respond(const ServiceType& type, const ServiceCall& call,
                   std::span<const std::uint8_t> payload, std::int64_t now_ns);

  // Encodes and sends one message transfer, with the next transfer id for its type.
  // kOk: all frames queued; kWouldBlock: the bus refused a frame (the rest of the transfer
  // is dropped, counted in tx_incomplete); kError: bus failure or encoding error.
  template <typename Msg>
  IoResult publish(const Msg& message, std::uint8_t priority, std::int64_t now_ns) {
    std::array<std::uint8_t, kMaxPayloadBytes> buf{};
    const std::size_t n = message.encode(buf);
    if (n == kEncodeError) {
      ++counters_.tx_encode_errors;
      return IoResult::kError;
    }
    return publishPayload(Msg::kType, priority, std::span<const std::uint8_t>(buf.data(), n),
                          now_ns);
  }
  IoResult publishPayload(const DataType& type, std::uint8_t priority,
                          std::span<const std::uint8_t> payload, std::int64_t now_ns);

  // Sends the heartbeat when due, then drains up to max_frames_per_poll received frames and
  // dispatches completed transfers. Never blocks. Returns the frames processed.
  std::size_t poll(std::int64_t now_ns);

  // Reported in our NodeStatus (the failsafe sets them).
  void setHealth(msg::NodeHealth health) { health_ = health; }
  void setMode(msg::NodeMode mode) { mode_ = mode; }
  void setVendorStatus(std::uint16_t code) { vendor_status_ = code; }
  // What our NodeStatus says at now_ns (GetNodeInfo's status field).
  [[nodiscard]] msg::NodeStatus status(std::int64_t now_ns) const;

  [[nodiscard]] const NodeCounters& counters() const { return counters_; }
  [[nodiscard]] const RxCounters& rxCounters() const { return receiver_.counters(); }
  [[nodiscard]] CanBus& bus() { return bus_; }

 private:
  struct Subscription {
    std::uint16_t data_type_id = 0;
    TransferHandler* handler = nullptr;
  };
  struct Service {
    ServiceType type;
    ServiceHandler* handler = nullptr;
  };
  struct TransferIdEntry {
    std::uint16_t data_type_id = 0;
    std::uint8_t next = 0;
  };
  std::uint8_t nextTransferId(std::uint16_t data_type_id);
  void sendHeartbeat(std::int64_t now_ns);
  void dispatch(const RxTransfer& transfer, std::size_t& requests_this_poll, std::int64_t now_ns);

  CanBus& bus_;
  NodeConfig config_;
  TransferReceiver receiver_;
  std::array<Subscription, kMaxSubscriptions> subs_{};
  std::size_t n_subs_ = 0;
  std::array<Service, kMaxServices> services_{};
  std::size_t n_services_ = 0;
  std::array<TransferIdEntry, kMaxPublishedTypes> tids_{};
  std::size_t n_tids_ = 0;
  bool started_ = false;
  std::int64_t start_ns_ = 0;
  std::int64_t next_heartbeat_ns_ = 0;
  msg::NodeHealth health_ = msg::NodeHealth::kOk;
  msg::NodeMode mode_ = msg::NodeMode::kInitialization;
  std::uint16_t vendor_status_ = 0;
  NodeCounters counters_;
};

}  // namespace ssl::hal::dronecan
