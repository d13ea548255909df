// DroneCanNode: transfer-id map, frame pump, dispatch table, NodeStatus heartbeat.
#include "hal/dronecan/node.hpp"

#include <algorithm>

#include "hal/dronecan/tail_byte.hpp"
#include "hal/dronecan/transfer_encoder.hpp"

namespace ssl::hal::dronecan {

DroneCanNode::DroneCanNode(CanBus& bus, const NodeConfig& config) : bus_(bus), config_(config) {
  receiver_.setLocalNodeId(valid() ? config_.node_id : 0);
}

bool DroneCanNode::serve(const ServiceType& type, ServiceHandler& handler) {
  for (std::size_t i = 0; i < n_services_; ++i) {
    if (services_[i].type.id == type.id) {
      ++counters_.subscribe_failures;
      return false;
    }
  }
  if (n_services_ == kMaxServices || type.max_response_bytes == 0 ||
      !receiver_.acceptRequests(type)) {
    ++counters_.subscribe_failures;
    return false;
  }
  services_[n_services_++] = Service{type, &handler};
  return true;
}

IoResult DroneCanNode::respond(const ServiceType& type, const ServiceCall& call,
                               std::span<const std::uint8_t> payload, std::int64_t now_ns) {
  std::array<CanFrame, framesForPayload(kMaxResponseBytes)> frames{};
  const ServiceHeader header{call.priority,       type.id, type.signature,  config_.node_id,
                             call.client_node_id, false,   call.transfer_id};
  const std::size_t n = payload.size() > kMaxResponseBytes
                            ? 0
                            : encodeServiceTransfer(header, payload, frames, now_ns);
  if (n == 0) {
    ++counters_.response_errors;
    return IoResult::kError;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const IoResult r = bus_.send(frames[i]);
    if (r != IoResult::kOk) {
      ++counters_.response_errors;  // the client times out and asks again
      return r;
    }
    ++counters_.tx_frames;
  }
  ++counters_.responses_sent;
  return IoResult::kOk;
}

bool DroneCanNode::subscribe(const DataType& type, TransferHandler& handler) {
  if (n_subs_ == kMaxSubscriptions || !receiver_.accept(type)) {
    ++counters_.subscribe_failures;
    return false;
  }
  subs_[n_subs_++] = Subscription{type.id, &handler};
  return true;
}

std::uint8_t DroneCanNode::nextTransferId(std::uint16_t data_type_id) {
  // Spec 4.1 "Transfer ID computation": one counter per transfer descriptor (our node,
  // broadcast, this type), starting at zero, wrapping at 32.
  for (std::size_t i = 0; i < n_tids_; ++i) {
    if (tids_[i].data_type_id == data_type_id) {
      const std::uint8_t tid = tids_[i].next;
      tids_[i].next = static_cast<std::uint8_t>((tid + 1) % kTransferIdModulo);
      return tid;
    }
  }
  if (n_tids_ < kMaxPublishedTypes) {
    tids_[n_tids_++] = TransferIdEntry{data_type_id, 1};
    return 0;
  }
  return 0;  // table full (more published types than configured): ids restart at 0
}

IoResult DroneCanNode::publishPayload(const DataType& type, std::uint8_t priority,
                                      std::span<const std::uint8_t> payload, std::int64_t now_ns) {
  std::array<CanFrame, framesForPayload(kMaxPayloadBytes)> frames{};
  const MessageHeader header{priority, type.id, type.signature, config_.node_id,
                             nextTransferId(type.id)};
  const std::size_t n = encodeTransfer(header, payload, frames, now_ns);
  if (n == 0) {
    ++counters_.tx_encode_errors;
    return IoResult::kError;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const IoResult r = bus_.send(frames[i]);
    if (r != IoResult::kOk) {
      ++counters_.tx_incomplete;  // the receivers will count a missing end or start
      return r;
    }
    ++counters_.tx_frames;
  }
  ++counters_.tx_transfers;
  return IoResult::kOk;
}

msg::NodeStatus DroneCanNode::status(std::int64_t now_ns) const {
  msg::NodeStatus status;
  const std::int64_t up_ns = started_ ? now_ns - start_ns_ : 0;
  status.uptime_sec = static_cast<std::uint32_t>(std::max<std::int64_t>(up_ns, 0) / 1'000'000'000);
  status.health = health_;
  status.mode = mode_;
  status.vendor_specific_status_code = vendor_status_;
  return status;
}

void DroneCanNode::sendHeartbeat(std::int64_t now_ns) {
  (void)publish(status(now_ns), config_.heartbeat_priority, now_ns);  // failures are counted
}

void DroneCanNode::dispatch(const RxTransfer& transfer, std::size_t& requests_this_poll,
                            std::int64_t now_ns) {
  if (transfer.kind == TransferKind::kRequest) {
    for (std::size_t i = 0; i < n_services_; ++i) {
      if (services_[i].type.id != transfer.data_type_id) continue;
      if (requests_this_poll == config_.max_requests_per_poll) {
        ++counters_.requests_dropped;
        return;
      }
      ++requests_this_poll;
      ++counters_.requests_served;
      const ServiceCall call{transfer.source_node_id, transfer.transfer_id, transfer.priority,
                             transfer.t_ns, now_ns};
      std::array<std::uint8_t, kMaxResponseBytes> response{};
      const std::size_t n = services_[i].handler->onRequest(transfer, call, response);
      if (n == kNoResponse) {
        ++counters_.requests_malformed;
      } else if (n > response.size() && n != kDeferResponse) {
        ++counters_.response_errors;  // the handler's encode failed
      } else if (n != kDeferResponse) {
        (void)respond(services_[i].type, call, std::span<const std::uint8_t>(response.data(), n),
                      now_ns);  // failures are counted
      }
      return;
    }
    return;
  }
  if (transfer.kind == TransferKind::kResponse) return;  // no client calls of our own yet
  for (std::size_t i = 0; i < n_subs_; ++i) {
    if (subs_[i].data_type_id == transfer.data_type_id) {
      subs_[i].handler->onTransfer(transfer);
      ++counters_.dispatched;
    }
  }
}

std::size_t DroneCanNode::poll(std::int64_t now_ns) {
  if (!started_) {
    started_ = true;
    start_ns_ = now_ns;
    next_heartbeat_ns_ = now_ns;
  }
  if (now_ns >= next_heartbeat_ns_) {
    sendHeartbeat(now_ns);
    next_heartbeat_ns_ += config_.heartbeat_period_ns;
    if (next_heartbeat_ns_ <= now_ns) next_heartbeat_ns_ = now_ns + config_.heartbeat_period_ns;
  }
  std::size_t processed = 0;
  std::size_t requests = 0;
  while (processed < config_.max_frames_per_poll) {
    CanFrame frame;
    const IoResult r = bus_.receive(frame);
    if (r == IoResult::kWouldBlock) break;
    if (r == IoResult::kError) {
      ++counters_.rx_bus_errors;
      break;
    }
    ++processed;
    RxTransfer transfer;
    if (!receiver_.push(frame, transfer)) continue;
    dispatch(transfer, requests, now_ns);
  }
  return processed;
}

}  // namespace ssl::hal::dronecan
