// decodeCanErrorFrame: linux/can/error.h's classes and controller details.
#include "drivers/can_error_report.hpp"

#include <linux/can/error.h>

namespace ssl::drivers {

std::optional<hal::CanBusState> CanErrorReport::impliedState() const {
  if (bus_off) return hal::CanBusState::kBusOff;
  if (restarted || back_to_active) return hal::CanBusState::kErrorActive;
  if (error_passive) return hal::CanBusState::kErrorPassive;
  return std::nullopt;
}

CanErrorReport decodeCanErrorFrame(const hal::CanFrame& frame) {
  CanErrorReport r;
  const std::uint32_t c = frame.id;
  const auto& d = frame.data;
  r.tx_timeout = (c & CAN_ERR_TX_TIMEOUT) != 0;
  r.lost_arbitration = (c & CAN_ERR_LOSTARB) != 0;
  r.controller = (c & CAN_ERR_CRTL) != 0;
  if (r.controller) {
    r.rx_overflow = (d[1] & CAN_ERR_CRTL_RX_OVERFLOW) != 0;
    r.tx_overflow = (d[1] & CAN_ERR_CRTL_TX_OVERFLOW) != 0;
    r.warning = (d[1] & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    r.error_passive = (d[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    r.back_to_active = (d[1] & CAN_ERR_CRTL_ACTIVE) != 0;
  }
  r.protocol = (c & CAN_ERR_PROT) != 0;
  if (r.protocol) {
    r.protocol_type = d[2];
    r.protocol_location = d[3];
  }
  r.transceiver = (c & CAN_ERR_TRX) != 0;
  if (r.transceiver) r.transceiver_status = d[4];
  r.no_ack = (c & CAN_ERR_ACK) != 0;
  r.bus_off = (c & CAN_ERR_BUSOFF) != 0;
  r.bus_error = (c & CAN_ERR_BUSERROR) != 0;
  r.restarted = (c & CAN_ERR_RESTARTED) != 0;
  // Controller-state frames have always carried the counters; CAN_ERR_CNT (Linux 6.2+) says
  // so explicitly for the other classes.
  r.has_counters = (c & CAN_ERR_CNT) != 0 || r.controller;
  if (r.has_counters) {
    r.tx_error_counter = d[6];
    r.rx_error_counter = d[7];
  }
  return r;
}

std::string describe(const CanErrorReport& r) {
  std::string s;
  const auto add = [&s](const char* what) {
    if (!s.empty()) s += ' ';
    s += what;
  };
  if (r.bus_off) add("bus-off");
  if (r.restarted) add("restarted");
  if (r.tx_timeout) add("tx-timeout");
  if (r.lost_arbitration) add("lost-arbitration");
  if (r.controller) {
    add("controller:");
    if (r.rx_overflow) add("rx-overflow");
    if (r.tx_overflow) add("tx-overflow");
    if (r.warning) add("warning");
    if (r.error_passive) add("error-passive");
    if (r.back_to_active) add("error-active");
  }
  if (r.protocol) add("protocol-violation");
  if (r.transceiver) add("transceiver");
  if (r.no_ack) add("no-ack");
  if (r.bus_error) add("bus-error");
  if (s.empty()) s = "unspecified error";
  if (r.has_counters) {
    s += " (tx " + std::to_string(r.tx_error_counter) + ", rx " +
         std::to_string(r.rx_error_counter) + ")";
  }
  return s;
}

}  // namespace ssl::drivers
