// candump -l log format: a hand-written parser (every error names the line) and formatter.
#include "hal/candump_log.hpp"

#include <algorithm>
#include <istream>
#include <ostream>
#include <string>

namespace ssl::hal {

namespace {

constexpr std::uint32_t kCanErrFlag = 0x20000000u;  // as in <linux/can.h>
constexpr char kHex[] = "0123456789ABCDEF";

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool parseHex(std::string_view s, std::uint32_t& value) {
  if (s.empty() || s.size() > 8) return false;
  value = 0;
  for (const char c : s) {
    const int v = hexValue(c);
    if (v < 0) return false;
    value = (value << 4) | static_cast<std::uint32_t>(v);
  }
  return true;
}

bool parseDecimal(std::string_view s, std::uint64_t& value) {
  if (s.empty() || s.size() > 18) return false;
  value = 0;
  for (const char c : s) {
    if (c < '0' || c > '9') return false;
    value = value * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return true;
}

Error lineError(int line_number, const std::string& message) {
  return Error{"line " + std::to_string(line_number) + ": " + message};
}

// Splits off the next whitespace-separated token.
std::string_view nextToken(std::string_view& s) {
  const std::size_t start = s.find_first_not_of(" \t\r");
  if (start == std::string_view::npos) {
    s = {};
    return {};
  }
  s.remove_prefix(start);
  const std::size_t end = std::min(s.find_first_of(" \t\r"), s.size());
  const std::string_view token = s.substr(0, end);
  s.remove_prefix(end);
  return token;
}

}  // namespace

std::string_view CandumpRecord::ifaceView() const {
  const auto end = std::find(iface.begin(), iface.end(), '\0');
  return {iface.data(), static_cast<std::size_t>(end - iface.begin())};
}

std::size_t formatCandump(const CanFrame& frame, std::string_view iface, std::span<char> out) {
  if (iface.empty() || iface.size() > 15 || out.size() < kCandumpMaxLine) return 0;
  std::size_t n = 0;
  auto put = [&](char c) { out[n++] = c; };
  auto put_digits = [&](std::uint64_t v, int digits) {
    for (int i = digits - 1; i >= 0; --i) {
      std::uint64_t p = 1;
      for (int k = 0; k < i; ++k) p *= 10;
      put(static_cast<char>('0' + (v / p) % 10));
    }
  };
  auto put_hex = [&](std::uint32_t v, int digits) {
    for (int i = digits - 1; i >= 0; --i) put(kHex[(v >> (4 * i)) & 0xFu]);
  };
  // candump prints "(%010lu.%06lu)": seconds zero-padded to ten digits. Negative times
  // (not from candump) are clamped to zero.
  const std::int64_t t = std::max<std::int64_t>(frame.timestamp_ns, 0);
  const auto sec = static_cast<std::uint64_t>(t / 1'000'000'000);
  const auto usec = static_cast<std::uint64_t>((t % 1'000'000'000) / 1000);
  put('(');
  put_digits(sec, 10);  // int64 nanoseconds reach 9.2e9 s: ten digits always suffice
  put('.');
  put_digits(usec, 6);
  put(')');
  put(' ');
  for (const char c : iface) put(c);
  put(' ');
  if (frame.isError()) {
    put_hex((frame.id & CanFrame::kExtIdMask) | kCanErrFlag, 8);
  } else if (frame.isExtended()) {
    put_hex(frame.id & CanFrame::kExtIdMask, 8);
  } else {
    put_hex(frame.id & CanFrame::kStdIdMask, 3);
  }
  put('#');
  const std::uint8_t dlc = std::min(frame.dlc, CanFrame::kMaxDlc);
  if (frame.isRtr()) {
    put('R');
    if (dlc > 0) put(kHex[dlc]);
  } else {
    for (std::uint8_t i = 0; i < dlc; ++i) {
      put(kHex[frame.data[i] >> 4]);
      put(kHex[frame.data[i] & 0xFu]);
    }
  }
  return n;
}

Result<CandumpRecord> parseCandumpLine(std::string_view line, int line_number) {
  CandumpRecord rec;
  std::string_view rest = line;
  const std::string_view ts = nextToken(rest);
  const std::string_view iface = nextToken(rest);
  const std::string_view ascii = nextToken(rest);
  if (ascii.empty()) {
    return lineError(line_number, "expected \"(SECONDS.MICROSECONDS) IFACE ID#DATA\"");
  }
  // asc2log and `candump -x` append the direction, R (received) or T (transmitted).
  const std::string_view direction = nextToken(rest);
  if ((!direction.empty() && direction != "R" && direction != "T") || !nextToken(rest).empty()) {
    return lineError(line_number, "unexpected text after the frame");
  }
  rec.direction = direction.empty() ? '\0' : direction.front();

  // Timestamp.
  const std::size_t dot = ts.find('.');
  if (ts.size() < 4 || ts.front() != '(' || ts.back() != ')' || dot == std::string_view::npos) {
    return lineError(line_number,
                     "timestamp \"" + std::string(ts) + "\" is not (SECONDS.MICROSECONDS)");
  }
  std::uint64_t sec = 0;
  std::uint64_t usec = 0;
  const std::string_view sec_s = ts.substr(1, dot - 1);
  const std::string_view usec_s = ts.substr(dot + 1, ts.size() - dot - 2);
  if (!parseDecimal(sec_s, sec) || usec_s.size() != 6 || !parseDecimal(usec_s, usec) ||
      sec > 9'000'000'000ull) {
    return lineError(line_number, "timestamp \"" + std::string(ts) +
                                      "\" must be (SECONDS.MICROSECONDS) with 6 decimals");
  }
  rec.t_ns =
      static_cast<std::int64_t>(sec) * 1'000'000'000 + static_cast<std::int64_t>(usec) * 1000;

  // Interface.
  if (iface.size() > 15) {
    return lineError(line_number,
                     "interface name \"" + std::string(iface) + "\" is longer than 15");
  }
  // What Linux accepts as a name (dev_valid_name: no '/' or ':'), and no control character:
  // a NUL would cut the name short (ifaceView) and the record could not be written back.
  const auto bad = std::find_if(iface.begin(), iface.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u < 0x20 || u == 0x7f || c == '/' || c == ':';
  });
  if (bad != iface.end()) {
    return lineError(line_number, "interface name has a control character, '/' or ':'");
  }
  std::copy(iface.begin(), iface.end(), rec.iface.begin());

  // Frame.
  const std::size_t hash = ascii.find('#');
  if (hash == std::string_view::npos) {
    return lineError(line_number, "frame \"" + std::string(ascii) + "\" has no '#'");
  }
  const std::string_view id_s = ascii.substr(0, hash);
  std::string_view data_s = ascii.substr(hash + 1);
  if (!data_s.empty() && data_s.front() == '#') {
    return lineError(line_number, "CAN FD frame (\"##\") not supported");
  }
  std::uint32_t id = 0;
  if ((id_s.size() != 3 && id_s.size() != 8) || !parseHex(id_s, id)) {
    return lineError(line_number, "CAN id \"" + std::string(id_s) +
                                      "\" must be 3 (standard) or 8 (extended) hex digits");
  }
  CanFrame& f = rec.frame;
  if (id_s.size() == 3) {
    if (id > CanFrame::kStdIdMask) {
      return lineError(line_number, "standard id " + std::string(id_s) + " above 7FF");
    }
    f.id = id;
  } else if ((id & kCanErrFlag) != 0) {
    if ((id & ~(CanFrame::kExtIdMask)) != kCanErrFlag) {
      return lineError(line_number, "id " + std::string(id_s) + " has bits above the error flag");
    }
    f.id = id & CanFrame::kExtIdMask;
    f.flags = CanFrame::kFlagError;
  } else {
    if (id > CanFrame::kExtIdMask) {
      return lineError(line_number, "extended id " + std::string(id_s) + " above 1FFFFFFF");
    }
    f.id = id;
    f.flags = CanFrame::kFlagExtended;
  }
  if (!data_s.empty() && (data_s.front() == 'R' || data_s.front() == 'r')) {
    f.flags = static_cast<std::uint8_t>(f.flags | CanFrame::kFlagRtr);
    data_s.remove_prefix(1);
    if (!data_s.empty()) {
      const int len = hexValue(data_s.front());
      if (data_s.size() != 1 || len < 0 || len > 8) {
        return lineError(line_number,
                         "remote frame length \"" + std::string(data_s) + "\" is not a digit 0..8");
      }
      f.dlc = static_cast<std::uint8_t>(len);
    }
  } else {
    std::size_t i = 0;
    while (i < data_s.size()) {
      if (data_s[i] == '.') {
        ++i;
        continue;
      }
      if (i + 1 >= data_s.size()) {
        return lineError(line_number,
                         "data \"" + std::string(data_s) + "\" has an odd number of hex digits");
      }
      const int hi = hexValue(data_s[i]);
      const int lo = hexValue(data_s[i + 1]);
      if (hi < 0 || lo < 0) {
        return lineError(line_number, "data \"" + std::string(data_s) + "\" is not hex");
      }
      if (f.dlc == CanFrame::kMaxDlc) {
        return lineError(line_number, "more than 8 data bytes (a CAN FD frame?)");
      }
      f.data[f.dlc++] = static_cast<std::uint8_t>(hi * 16 + lo);
      i += 2;
    }
  }
  f.timestamp_ns = rec.t_ns;
  return rec;
}

Result<std::vector<CandumpRecord>> readCandumpLog(std::istream& in, std::string_view source_name) {
  std::vector<CandumpRecord> records;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    Result<CandumpRecord> rec = parseCandumpLine(line, line_number);
    if (!rec.ok()) {
      // "line N: msg" -> "SOURCE:N: msg", the FILE:LINE: form of the config loaders.
      const std::string& m = rec.error().message;
      return Error{std::string(source_name) + ":" + std::to_string(line_number) + ":" +
                   m.substr(m.find(':') + 1)};
    }
    records.push_back(*rec);
  }
  if (in.bad()) return Error{std::string(source_name) + ": read error"};
  return records;
}

void writeCandumpLog(std::ostream& out, std::span<const CandumpRecord> records) {
  std::array<char, kCandumpMaxLine> buf{};
  for (const CandumpRecord& r : records) {
    CanFrame f = r.frame;
    f.timestamp_ns = r.t_ns;
    const std::size_t n = formatCandump(f, r.ifaceView(), buf);
    out.write(buf.data(), static_cast<std::streamsize>(n));
    if (r.direction == 'R' || r.direction == 'T') {
      out.put(' ');
      out.put(r.direction);
    }
    out.put('\n');
  }
}

}  // namespace ssl::hal
