// IoResult: the three-state outcome of a non-blocking hardware operation.
#pragma once

#include <cstdint>

namespace ssl::hal {

// Non-blocking I/O has three outcomes, as in ArduPilot's AP_HAL (1 / 0 / -1):
//  - kOk:         the operation happened (a frame was sent, received, acquired...);
//  - kWouldBlock: nothing to do now (no frame pending, no room in the transmit queue, no
//                 event, timeout elapsed). Not an error: try again on the next cycle;
//  - kError:      the device failed (the implementation counts the failure and exposes the
//                 reason through its state and counters).
enum class IoResult : std::uint8_t { kOk, kWouldBlock, kError };

}  // namespace ssl::hal
