// Transfer reassembly: the specification's receiver state update (non-redundant interface).
#include "hal/dronecan/transfer_receiver.hpp"

#include <algorithm>

#include "hal/dronecan/tail_byte.hpp"
#include "hal/dronecan/transfer_crc.hpp"
#include "hal/dronecan/transfer_encoder.hpp"

namespace ssl::hal::dronecan {

bool TransferReceiver::accept(const DataType& type) {
  if (findType(type.id) != nullptr) return true;
  if (n_types_ == kMaxTypes || type.max_payload_bytes > kMaxPayloadBytes) return false;
  types_[n_types_++] = type;
  return true;
}

const DataType* TransferReceiver::findType(std::uint16_t data_type_id) const {
  for (std::size_t i = 0; i < n_types_; ++i) {
    if (types_[i].id == data_type_id) return &types_[i];
  }
  return nullptr;
}

bool TransferReceiver::acceptRequests(const ServiceType& type) { return acceptService(type, true); }

bool TransferReceiver::acceptResponses(const ServiceType& type) {
  return acceptService(type, false);
}

bool TransferReceiver::acceptService(const ServiceType& type, bool requests) {
  const std::size_t bytes = requests ? type.max_request_bytes : type.max_response_bytes;
  if (bytes > kMaxPayloadBytes) return false;
  for (std::size_t i = 0; i < n_services_; ++i) {
    if (services_[i].type.id == type.id) {
      (requests ? services_[i].requests : services_[i].responses) = true;
      return true;
    }
  }
  if (n_services_ == kMaxServices) return false;
  services_[n_services_] = AcceptedService{type, requests, !requests};
  ++n_services_;
  return true;
}

bool TransferReceiver::lookUp(const CanIdFields& id, DataType& type) {
  if (id.kind == TransferKind::kMessage || id.kind == TransferKind::kAnonymous) {
    const DataType* t = findType(id.data_type_id);
    // Anonymous frames carry only the two low bits of the type id: accept them only for
    // types whose id fits (the specification allows anonymous transfers of ids 0..3).
    if (t == nullptr || (id.kind == TransferKind::kAnonymous && t->id > 3)) {
      ++counters_.ignored_type;
      return false;
    }
    type = *t;
    return true;
  }
  const bool request = id.kind == TransferKind::kRequest;
  if (local_node_id_ == 0 || id.destination_node_id != local_node_id_) {
    ++counters_.ignored_service;
    return false;
  }
  for (std::size_t i = 0; i < n_services_; ++i) {
    const AcceptedService& s = services_[i];
    if (s.type.id != id.data_type_id || !(request ? s.requests : s.responses)) continue;
    type = DataType{s.type.id, s.type.signature,
                    request ? s.type.max_request_bytes : s.type.max_response_bytes, s.type.name};
    return true;
  }
  ++counters_.ignored_service;
  return false;
}

TransferReceiver::Session* TransferReceiver::findSession(const CanIdFields& id, std::int64_t t_ns) {
  Session* free_slot = nullptr;
  Session* oldest_stale = nullptr;
  for (Session& s : sessions_) {
    if (!s.used) {
      if (free_slot == nullptr) free_slot = &s;
      continue;
    }
    if (s.kind == id.kind && s.data_type_id == id.data_type_id &&
        s.source_node_id == id.source_node_id) {
      return &s;
    }
    // A session silent for the transfer-id timeout may be reused (spec: "nodes are allowed
    // to remove any receiver state ... once the state reaches the transfer ID timeout").
    if (t_ns - s.t_last_ns > tid_timeout_ns_ &&
        (oldest_stale == nullptr || s.t_last_ns < oldest_stale->t_last_ns)) {
      oldest_stale = &s;
    }
  }
  Session* s = free_slot != nullptr ? free_slot : oldest_stale;
  if (s == nullptr) return nullptr;
  *s = Session{};
  s->used = true;
  s->kind = id.kind;
  s->data_type_id = id.data_type_id;
  s->source_node_id = id.source_node_id;
  return s;
}

bool TransferReceiver::deliver(const CanIdFields& id, std::uint8_t priority,
                               std::uint8_t transfer_id, std::int64_t t_ns,
                               std::span<const std::uint8_t> payload, RxTransfer& out) {
  out = RxTransfer{id.kind, id.data_type_id, id.source_node_id,     priority, transfer_id,
                   t_ns,    payload,         id.destination_node_id};
  ++counters_.transfers;
  return true;
}

void TransferReceiver::abandon(Session& s) {
  // The rest of this transfer's frames carry the old transfer id: they are counted as stale.
  s.in_progress = false;
  s.length = 0;
  s.toggle = false;
  s.transfer_id = static_cast<std::uint8_t>((s.transfer_id + 1) % kTransferIdModulo);
}

bool TransferReceiver::push(const CanFrame& frame, RxTransfer& out) {
  ++counters_.frames;
  if (!frame.isExtended() || frame.isRtr() || frame.isError()) {
    ++counters_.ignored_foreign;
    return false;
  }
  if (frame.dlc == 0 || frame.dlc > CanFrame::kMaxDlc) {
    ++counters_.bad_length;  // no tail byte
    return false;
  }
  const CanIdFields id = parseCanId(frame.id);
  DataType type_found;
  if (!lookUp(id, type_found)) return false;
  const DataType* type = &type_found;
  const TailByte tail = TailByte::parse(frame.data[frame.dlc - 1]);
  const std::size_t n = frame.dlc - 1u;  // payload bytes in this frame
  const std::int64_t t_ns = frame.timestamp_ns;
  const bool single = tail.start && tail.end;

  auto deliver_single = [&](std::uint8_t tid) {
    std::copy_n(frame.data.begin(), n, single_.begin());
    return deliver(id, id.priority, tid, t_ns, std::span<const std::uint8_t>(single_.data(), n),
                   out);
  };

  if (id.kind == TransferKind::kAnonymous) {
    if (!single) {
      ++counters_.anonymous_multiframe;
      return false;
    }
    if (tail.toggle) {
      ++counters_.bad_toggle;
      return false;
    }
    if (n > type->max_payload_bytes) {
      ++counters_.too_long;
      return false;
    }
    return deliver_single(tail.transfer_id);
  }

  Session* s = findSession(id, t_ns);
  if (s == nullptr) {
    ++counters_.no_session;
    return false;
  }
  s->t_last_ns = t_ns;

  // Specification 4.1, "State update in a non-redundant interface configuration".
  const bool tid_timed_out = s->initialized && t_ns - s->t_first_ns > tid_timeout_ns_;
  const bool not_previous_tid = transferIdForwardDistance(tail.transfer_id, s->transfer_id) > 1;
  if (!s->initialized || tid_timed_out || (tail.start && not_previous_tid)) {
    if (s->in_progress) {
      if (tid_timed_out) {
        ++counters_.timed_out;
      } else {
        ++counters_.missing_end;
      }
    }
    s->initialized = true;
    s->in_progress = false;
    s->transfer_id = tail.transfer_id;
    s->length = 0;
    s->toggle = false;
    if (!tail.start) {
      // The start of this transfer was missed: skip its remaining frames.
      s->transfer_id = static_cast<std::uint8_t>((tail.transfer_id + 1) % kTransferIdModulo);
      ++counters_.missed_start;
      return false;
    }
  }

  if (tail.transfer_id != s->transfer_id) {
    if (transferIdForwardDistance(tail.transfer_id, s->transfer_id) == 1) {
      ++counters_.stale;  // a repeat of the transfer we just finished (or abandoned)
    } else {
      ++counters_.bad_transfer_id;
    }
    return false;
  }
  if (tail.toggle != s->toggle) {
    ++counters_.bad_toggle;
    return false;
  }
  if (!tail.start && !s->in_progress) {
    ++counters_.missed_start;
    return false;
  }

  if (single) {
    if (n > type->max_payload_bytes) {
      ++counters_.too_long;
      abandon(*s);
      return false;
    }
    s->t_first_ns = t_ns;
    s->priority = id.priority;
    s->transfer_id = static_cast<std::uint8_t>((s->transfer_id + 1) % kTransferIdModulo);
    s->toggle = false;
    return deliver_single(tail.transfer_id);
  }

  // Multi-frame: every frame but the last is full; the last carries at least one byte.
  if ((!tail.end && frame.dlc != CanFrame::kMaxDlc) || (tail.end && n == 0)) {
    ++counters_.bad_length;
    if (s->in_progress || tail.start) abandon(*s);
    return false;
  }
  if (tail.start) {
    s->t_first_ns = t_ns;
    s->priority = id.priority;
    s->length = 0;
    s->in_progress = true;
  }
  if (s->length + n > type->max_payload_bytes + 2) {
    ++counters_.too_long;
    abandon(*s);
    return false;
  }
  std::copy_n(frame.data.begin(), n, s->buffer.begin() + static_cast<std::ptrdiff_t>(s->length));
  s->length += n;
  s->toggle = !s->toggle;
  if (!tail.end) {
    ++counters_.in_progress_frames;
    return false;
  }

  const auto crc_rx =
      static_cast<std::uint16_t>(s->buffer[0] | (static_cast<std::uint16_t>(s->buffer[1]) << 8));
  TransferCrc crc = TransferCrc::seeded(type->signature);
  const std::span<const std::uint8_t> payload(s->buffer.data() + 2, s->length - 2);
  crc.add(payload);
  const std::uint8_t tid = s->transfer_id;
  if (crc.value() != crc_rx) {
    ++counters_.bad_crc;
    abandon(*s);
    return false;
  }
  s->in_progress = false;
  s->toggle = false;
  s->transfer_id = static_cast<std::uint8_t>((tid + 1) % kTransferIdModulo);
  return deliver(id, s->priority, tid, s->t_first_ns, payload, out);
}

}  // namespace ssl::hal::dronecan
