// candump -l format: golden lines, errors that name the line, round trip.
#include "hal/candump_log.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace ssl::hal {
namespace {

std::string format(const CanFrame& f, std::string_view iface = "can0") {
  std::array<char, kCandumpMaxLine> buf{};
  const std::size_t n = formatCandump(f, iface, buf);
  return std::string(buf.data(), n);
}

TEST(Candump, ParsesTheCanonicalLine) {
  const auto r = parseCandumpLine("(1699999999.123456) can0 123#DEADBEEF", 1);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->t_ns, 1699999999123456000);
  EXPECT_EQ(r->ifaceView(), "can0");
  EXPECT_EQ(r->frame.id, 0x123u);
  EXPECT_FALSE(r->frame.isExtended());
  EXPECT_EQ(r->frame.dlc, 4);
  EXPECT_EQ(r->frame.data[0], 0xDE);
  EXPECT_EQ(r->frame.data[3], 0xEF);
  EXPECT_EQ(r->frame.timestamp_ns, r->t_ns);
}

TEST(Candump, ExtendedRemoteErrorAndSeparators) {
  auto r = parseCandumpLine("(0000000001.000001) vcan0 0804060A#01.03.ff", 1);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(r->frame.isExtended());
  EXPECT_EQ(r->frame.id, 0x0804060Au);
  EXPECT_EQ(r->frame.dlc, 3);
  EXPECT_EQ(r->frame.data[2], 0xFF);
  EXPECT_EQ(r->t_ns, 1'000'001'000);
  r = parseCandumpLine("(1.000000) can1 12345678#", 2);  // extended, no data
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->frame.dlc, 0);
  r = parseCandumpLine("(1.000000) can1 7FF#R3", 3);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->frame.isRtr());
  EXPECT_EQ(r->frame.dlc, 3);
  r = parseCandumpLine("(1.000000) can1 20000040#0000000000000000", 4);  // bus-off error
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->frame.isError());
  EXPECT_EQ(r->frame.id, 0x40u);
  EXPECT_EQ(r->frame.dlc, 8);
}

TEST(Candump, FormatsLikeCandump) {
  CanFrame f = CanFrame::standard(0x123, {0xDE, 0xAD, 0xBE, 0xEF});
  f.timestamp_ns = 1699999999123456789;  // sub-microsecond digits are truncated
  EXPECT_EQ(format(f), "(1699999999.123456) can0 123#DEADBEEF");
  f = CanFrame::extended(0x0804060A, {0x01, 0x03, 0xFF, 0xFF, 0xF7, 0xC0, 0x20, 0xC3});
  f.timestamp_ns = 5'000'000;
  EXPECT_EQ(format(f, "vcan0"), "(0000000000.005000) vcan0 0804060A#0103FFFFF7C020C3");
  f = CanFrame::standard(0x7FF, {});
  f.flags = CanFrame::kFlagRtr;
  f.dlc = 2;
  EXPECT_EQ(format(f), "(0000000000.000000) can0 7FF#R2");
  f = CanFrame{};
  f.flags = CanFrame::kFlagError;
  f.id = 0x40;
  f.dlc = 8;
  EXPECT_EQ(format(f), "(0000000000.000000) can0 20000040#0000000000000000");
  std::array<char, 10> small{};
  EXPECT_EQ(formatCandump(f, "can0", small), 0u);
  EXPECT_EQ(format(f, "a-very-long-interface"), "");
}

TEST(Candump, ErrorsNameTheLineAndTheProblem) {
  struct Case {
    const char* line;
    const char* expect;
  };
  const Case cases[] = {
      {"(1.5) can0 123#00", "6 decimals"},
      {"1.000000 can0 123#00", "is not (SECONDS.MICROSECONDS)"},
      {"(1.000000) can0", "expected"},
      {"(1.000000) can0 1234#00", "3 (standard) or 8 (extended)"},
      {"(1.000000) can0 800#00", "above 7FF"},
      {"(1.000000) can0 123#0", "odd number"},
      {"(1.000000) can0 123#GG", "not hex"},
      {"(1.000000) can0 123#000000000000000000", "more than 8"},
      {"(1.000000) can0 123##1DEAD", "CAN FD"},
      {"(1.000000) can0 123", "no '#'"},
      {"(1.000000) can0 123#00 extra", "unexpected text"},
      {"(1.000000) can0 40000000#00", "above 1FFFFFFF"},
      {"(1.000000) can0 123#R9", "0..8"},
  };
  for (const Case& c : cases) {
    const auto r = parseCandumpLine(c.line, 42);
    ASSERT_FALSE(r.ok()) << c.line;
    EXPECT_NE(r.error().message.find("line 42: "), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(c.expect), std::string::npos) << r.error().message;
  }
  std::istringstream in("(1.000000) can0 123#00\n\n(2.000000) can0 123#0\n");
  const auto log = readCandumpLog(in, "dive.log");
  ASSERT_FALSE(log.ok());
  EXPECT_EQ(log.error().message.rfind("dive.log:3: ", 0), 0u) << log.error().message;
}

// Found by candump_log_fuzzer: an interface name starting with NUL bytes was accepted, read
// back as "" (ifaceView stops at the NUL) and formatCandump refused to write the record.
TEST(Candump, RefusesInterfaceNamesItCouldNotWriteBack) {
  const std::string fuzz_input("(169.123456)\t\0\0\0$0 123#", 23);
  std::istringstream in(fuzz_input);
  const auto log = readCandumpLog(in, "fuzz.log");
  ASSERT_FALSE(log.ok());
  EXPECT_EQ(log.error().message, "fuzz.log:1: interface name has a control character, '/' or ':'");
  for (const char* line :
       {"(1.000000) ca\x01n0 123#00", "(1.000000) can/0 123#00", "(1.000000) can0:1 123#00"}) {
    EXPECT_FALSE(parseCandumpLine(line, 1).ok()) << line;
  }
  EXPECT_TRUE(parseCandumpLine("(1.000000) vcan-0_a.b 123#00", 1).ok());
}

TEST(Candump, RoundTripsRandomFrames) {
  std::mt19937 rng(5);
  std::vector<CandumpRecord> records;
  for (int i = 0; i < 500; ++i) {
    CandumpRecord r;
    const std::string iface = i % 2 ? "can0" : "vcan12";
    std::copy(iface.begin(), iface.end(), r.iface.begin());
    r.t_ns = static_cast<std::int64_t>(rng() % 2'000'000'000u) * 1000 * 1000 +
             (rng() % 1'000'000) * 1000;
    CanFrame& f = r.frame;
    const auto kind = static_cast<unsigned>(rng() % 4);
    f.flags = kind == 0   ? 0
              : kind == 1 ? CanFrame::kFlagExtended
              : kind == 2 ? static_cast<std::uint8_t>(CanFrame::kFlagExtended | CanFrame::kFlagRtr)
                          : CanFrame::kFlagError;
    f.id = static_cast<std::uint32_t>(rng()) &
           (kind == 0 ? CanFrame::kStdIdMask : CanFrame::kExtIdMask);
    f.dlc = static_cast<std::uint8_t>(rng() % 9);
    if (!f.isRtr()) {
      for (std::uint8_t k = 0; k < f.dlc; ++k) f.data[k] = static_cast<std::uint8_t>(rng());
    }
    f.timestamp_ns = r.t_ns;
    records.push_back(r);
  }
  std::stringstream io;
  writeCandumpLog(io, records);
  const auto back = readCandumpLog(io, "mem");
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_EQ((*back)[i].t_ns, records[i].t_ns) << i;
    EXPECT_EQ((*back)[i].ifaceView(), records[i].ifaceView()) << i;
    EXPECT_TRUE((*back)[i].frame.sameContent(records[i].frame)) << i;
  }
}

TEST(Candump, AcceptsTheDirectionTokenOfAsc2log) {
  EXPECT_TRUE(parseCandumpLine("(1.000000) can0 123#00 R", 1).ok());
  EXPECT_TRUE(parseCandumpLine("(1.000000) can0 123#00 T", 1).ok());
  EXPECT_FALSE(parseCandumpLine("(1.000000) can0 123#00 X", 1).ok());
}

// The direction is kept (recordings tell received from sent frames by it) and written back.
TEST(Candump, KeepsAndWritesTheDirection) {
  EXPECT_EQ(parseCandumpLine("(1.000000) can0 123#00 R", 1)->direction, 'R');
  EXPECT_EQ(parseCandumpLine("(1.000000) can0 123#00 T", 1)->direction, 'T');
  EXPECT_EQ(parseCandumpLine("(1.000000) can0 123#00", 1)->direction, '\0');
  std::istringstream in("(1.000000) can0 123#00 T\n(2.000000) can0 456#01\n");
  const auto records = readCandumpLog(in, "x.log");
  ASSERT_TRUE(records.ok()) << records.error().message;
  std::ostringstream out;
  writeCandumpLog(out, *records);
  EXPECT_EQ(out.str(), "(0000000001.000000) can0 123#00 T\n(0000000002.000000) can0 456#01\n");
}

// Our log through can-utils and back: log2asc must read what we write, and we must read
// what asc2log writes. asc2log re-bases the timestamps on the current date, so only the
// intervals, ids and data are compared.
TEST(Candump, InteroperatesWithCanUtils) {
  if (std::system("command -v log2asc >/dev/null 2>&1 && command -v asc2log >/dev/null 2>&1") !=
      0) {
    GTEST_SKIP() << "can-utils (log2asc, asc2log) not installed: scripts/install-deps.sh";
  }
  std::vector<CandumpRecord> records;
  for (int i = 0; i < 20; ++i) {
    CandumpRecord r;
    std::copy_n("can0", 4, r.iface.begin());
    r.t_ns = 1'700'000'000'000'000'000 + i * 12'345'000;
    r.frame = i % 2 ? CanFrame::extended(0x0804060A + static_cast<std::uint32_t>(i), {1, 2, 3})
                    : CanFrame::standard(0x100 + static_cast<std::uint32_t>(i), {0xAB});
    r.frame.data[0] = static_cast<std::uint8_t>(i);
    records.push_back(r);
  }
  const std::string dir = std::string(SSL_BINARY_DIR) + "/candump_interop";
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  {
    std::ofstream out(dir + "/ours.log");
    writeCandumpLog(out, records);
  }
  const std::string cmd = "cd " + dir + " && log2asc -I ours.log -O ours.asc can0 >/dev/null 2>&1" +
                          " && asc2log -I ours.asc -O back.log >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(dir + "/back.log");
  const auto back = readCandumpLog(in, "back.log");
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->size(), records.size());
  for (std::size_t i = 0; i < records.size(); ++i) {
    EXPECT_TRUE((*back)[i].frame.sameContent(records[i].frame)) << i;
    EXPECT_EQ((*back)[i].t_ns - (*back)[0].t_ns, records[i].t_ns - records[0].t_ns) << i;
  }
}

}  // namespace
}  // namespace ssl::hal
