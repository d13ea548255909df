// candump -l log lines: "(1699999999.123456) can0 123#DEADBEEF", read and written.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string_view>
#include <vector>

#include "base/result.hpp"
#include "hal/can_frame.hpp"

namespace ssl::hal {

// The format of can-utils' `candump -l` (and what canplayer and log2asc read): a timestamp
// in seconds with exactly six decimals in parentheses, the interface name, then the frame:
// a 3-hex-digit standard id or an 8-hex-digit extended id, '#', the data bytes in hex
// (uppercase when written; '.' separators accepted when read). Remote frames are 'R'
// optionally followed by the length digit; error frames are 8-digit ids with CAN_ERR_FLAG
// (0x20000000) set. A trailing direction token (R or T, as asc2log and `candump -x` write)
// is accepted and kept in `direction` (the service's recordings use it to tell what the bus
// received from what the service sent). CAN FD lines ("##") are refused with an error.
struct CandumpRecord {
  std::int64_t t_ns = 0;         // the log's clock (candump writes wall-clock time)
  std::array<char, 16> iface{};  // NUL-terminated, at most 15 characters (IFNAMSIZ)
  CanFrame frame;                // frame.timestamp_ns == t_ns
  char direction = 0;            // 'R' (received), 'T' (transmitted), 0: the line had none

  [[nodiscard]] std::string_view ifaceView() const;
};

// Longest line formatCandump() writes (no newline): "(" 10+1+6 ") " 15 " " 8 "#" 16.
inline constexpr std::size_t kCandumpMaxLine = 64;

// Writes one line (no newline) into `out`; returns its length, or 0 if `out` is too small
// or the interface name is longer than 15. No allocation: usable from the loop.
std::size_t formatCandump(const CanFrame& frame, std::string_view iface, std::span<char> out);

// Parses one line; the error says what is wrong, prefixed with "line N". The interface name
// is refused when longer than 15 or holding a control character, '/' or ':' (what Linux
// refuses too): every record read can be written back by formatCandump.
Result<CandumpRecord> parseCandumpLine(std::string_view line, int line_number);

// Reads a whole log (blank lines skipped). Errors are "SOURCE:LINE: message".
Result<std::vector<CandumpRecord>> readCandumpLog(std::istream& in, std::string_view source_name);

// Writes records, one line each (with " R" / " T" after the frame when `direction` is set).
void writeCandumpLog(std::ostream& out, std::span<const CandumpRecord> records);

}  // namespace ssl::hal
