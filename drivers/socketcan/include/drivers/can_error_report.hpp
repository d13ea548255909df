// CanErrorReport: the content of one SocketCAN error frame, decoded (pure; no socket needed).
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "hal/can_bus.hpp"
#include "hal/can_frame.hpp"

namespace ssl::drivers {

// What a CAN controller reports through an error frame (linux/can/error.h: the class bits
// are in can_id, the details in data[0..7]). A frame may carry several classes at once.
struct CanErrorReport {
  bool tx_timeout = false;             // CAN_ERR_TX_TIMEOUT: the netdevice gave up on a frame
  bool lost_arbitration = false;       // CAN_ERR_LOSTARB (bit position in data[0])
  bool controller = false;             // CAN_ERR_CRTL: details below from data[1]
  bool rx_overflow = false;            //   controller RX buffer overflow (frames lost)
  bool tx_overflow = false;            //   controller TX buffer overflow
  bool warning = false;                //   RX or TX error counter reached the warning level (96)
  bool error_passive = false;          //   RX or TX error counter reached error passive (128)
  bool back_to_active = false;         //   recovered to error active
  bool protocol = false;               // CAN_ERR_PROT: bit, form, stuff... (data[2], data[3])
  std::uint8_t protocol_type = 0;      // data[2]: CAN_ERR_PROT_* bits
  std::uint8_t protocol_location = 0;  // data[3]: CAN_ERR_PROT_LOC_*
  bool transceiver = false;            // CAN_ERR_TRX (wiring status in data[4])
  std::uint8_t transceiver_status = 0;
  bool no_ack = false;        // CAN_ERR_ACK: nobody acknowledged our frame (alone on the bus?)
  bool bus_off = false;       // CAN_ERR_BUSOFF: the controller left the bus
  bool bus_error = false;     // CAN_ERR_BUSERROR
  bool restarted = false;     // CAN_ERR_RESTARTED: the controller is back after a bus-off
  bool has_counters = false;  // data[6], data[7] hold the counters (CAN_ERR_CNT or CRTL)
  std::uint8_t tx_error_counter = 0;
  std::uint8_t rx_error_counter = 0;

  // The controller state this report moves the bus to, if it says one: bus-off; restarted
  // or back to active; error passive. Warnings leave the state as it was.
  [[nodiscard]] std::optional<hal::CanBusState> impliedState() const;
};

// Decodes an error frame (frame.isError(); frame.id holds the CAN_ERR_* class bits).
[[nodiscard]] CanErrorReport decodeCanErrorFrame(const hal::CanFrame& frame);

// One line for a log: "bus-off", "controller: rx-overflow error-passive (tx 130, rx 0)"...
[[nodiscard]] std::string describe(const CanErrorReport& report);

}  // namespace ssl::drivers
