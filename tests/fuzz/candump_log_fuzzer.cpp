// Fuzz target: the candump -l log reader (readCandumpLog) and its writer's round trip.
#include <array>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "fuzz_check.hpp"
#include "hal/candump_log.hpp"

namespace {

using ssl::hal::CandumpRecord;

bool sameRecord(const CandumpRecord& a, const CandumpRecord& b) {
  return a.t_ns == b.t_ns && a.ifaceView() == b.ifaceView() && a.frame.sameContent(b.frame) &&
         a.frame.timestamp_ns == b.frame.timestamp_ns;
}

}  // namespace

// Properties: an error names the source and a line; every record read can be written back
// (formatCandump succeeds within kCandumpMaxLine) and reads back as the same record, alone
// and as a whole log.
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  auto log = ssl::hal::readCandumpLog(in, "fuzz.log");
  if (!log.ok()) {
    FUZZ_CHECK(log.error().message.rfind("fuzz.log:", 0) == 0);
    return 0;
  }
  std::array<char, ssl::hal::kCandumpMaxLine> buf{};
  for (const CandumpRecord& r : *log) {
    FUZZ_CHECK(r.frame.dlc <= ssl::hal::CanFrame::kMaxDlc);
    const std::size_t n = ssl::hal::formatCandump(r.frame, r.ifaceView(), buf);
    FUZZ_CHECK(n > 0 && n <= buf.size());
    auto again = ssl::hal::parseCandumpLine(std::string_view(buf.data(), n), 1);
    FUZZ_CHECK(again.ok());
    FUZZ_CHECK(sameRecord(r, *again));
  }
  std::ostringstream out;
  ssl::hal::writeCandumpLog(out, *log);
  std::istringstream back_in(out.str());
  auto back = ssl::hal::readCandumpLog(back_in, "fuzz.log");
  FUZZ_CHECK(back.ok() && back->size() == log->size());
  for (std::size_t i = 0; i < log->size(); ++i) FUZZ_CHECK(sameRecord((*log)[i], (*back)[i]));
  return 0;
}
