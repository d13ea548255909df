// SocketCanBus against the kernel's vcan: a raw peer socket and can-utils as the other nodes.
#include <gtest/gtest.h>
#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "drivers/socketcan_bus.hpp"
#include "drivers/unique_fd.hpp"
#include "vm_env.hpp"

namespace ssl::drivers {
namespace {

using hal::CanBusState;
using hal::CanFrame;
using hal::IoResult;
using kernel_test::shell;
using kernel_test::vmEnv;

std::int64_t monoNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The other node on the bus: a plain raw socket, written the can-utils way, so the driver
// is checked against the kernel and not against itself.
class Peer {
 public:
  explicit Peer(const std::string& ifname) {
    fd_.reset(::socket(PF_CAN, SOCK_RAW, CAN_RAW));
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(if_nametoindex(ifname.c_str()));
    EXPECT_EQ(::bind(fd_.get(), reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0)
        << std::strerror(errno);
  }
  void send(std::uint32_t can_id, std::vector<std::uint8_t> bytes) {
    can_frame cf{};
    cf.can_id = can_id;
    cf.len = static_cast<std::uint8_t>(bytes.size());
    std::memcpy(cf.data, bytes.data(), bytes.size());
    ASSERT_EQ(::write(fd_.get(), &cf, sizeof cf), static_cast<ssize_t>(sizeof cf))
        << std::strerror(errno);
  }
  // A controller's error frame, as a CAN driver would raise it (vcan has no controller, so
  // the peer injects it: the kernel delivers it like a real one to error-mask subscribers).
  void sendError(std::uint32_t err_class, std::uint8_t d1 = 0, std::uint8_t tx_cnt = 0,
                 std::uint8_t rx_cnt = 0) {
    send(CAN_ERR_FLAG | err_class, {0, d1, 0, 0, 0, 0, tx_cnt, rx_cnt});
  }
  bool receive(can_frame& cf, int timeout_ms) {
    pollfd p{fd_.get(), POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) != 1) return false;
    return ::read(fd_.get(), &cf, sizeof cf) == static_cast<ssize_t>(sizeof cf);
  }

 private:
  UniqueFd fd_;
};

// Receives one data frame, waiting up to 1 s for it.
IoResult receiveWithin1s(SocketCanBus& bus, CanFrame& frame) {
  for (int i = 0; i < 100; ++i) {
    const IoResult r = bus.receive(frame);
    if (r != IoResult::kWouldBlock) return r;
    bus.waitReadable(10'000'000);
  }
  return IoResult::kWouldBlock;
}

// Waits until something (here: an error frame) is pending, then lets receive() take it.
IoResult receiveOnceReadable(SocketCanBus& bus, CanFrame& frame) {
  bus.waitReadable(1'000'000'000);
  return bus.receive(frame);
}

class SocketCanKernel : public ::testing::Test {
 protected:
  void SetUp() override {
    ifname_ = vmEnv("SSL_VM_CAN");
    ASSERT_FALSE(ifname_.empty());
  }
  std::unique_ptr<SocketCanBus> openBus(SocketCanConfig config = {}) {
    config.interface = ifname_;
    auto bus = SocketCanBus::open(config);
    EXPECT_TRUE(bus.ok()) << (bus.ok() ? "" : bus.error().message);
    return bus.ok() ? std::move(bus.value()) : nullptr;
  }
  std::string ifname_;
};

TEST_F(SocketCanKernel, MissingInterfaceIsAnErrorNamingIt) {
  auto bus = SocketCanBus::open(SocketCanConfig{"nocan7", {}, 0, 0});
  ASSERT_FALSE(bus.ok());
  EXPECT_NE(bus.error().message.find("nocan7"), std::string::npos) << bus.error().message;
  EXPECT_NE(bus.error().message.find("ENODEV"), std::string::npos) << bus.error().message;
}

TEST_F(SocketCanKernel, ThousandFramesFromPeerArriveInOrderWithKernelTimestamps) {
  auto bus = openBus();
  ASSERT_TRUE(bus);
  Peer peer(ifname_);
  // Batches of 100: the default receive buffer holds a few hundred frames (the next test
  // shows what happens past it).
  std::int64_t last_t = 0;
  for (std::uint32_t batch = 0; batch < 10; ++batch) {
    const std::int64_t t_before = monoNs();
    for (std::uint32_t i = batch * 100; i < (batch + 1) * 100; ++i) {
      peer.send(CAN_EFF_FLAG | (0x1000 + i),
                {static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(i >> 8), 0xAB});
    }
    const std::int64_t t_after = monoNs();
    for (std::uint32_t i = batch * 100; i < (batch + 1) * 100; ++i) {
      CanFrame f;
      ASSERT_EQ(receiveWithin1s(*bus, f), IoResult::kOk) << "frame " << i;
      ASSERT_TRUE(f.isExtended());
      ASSERT_EQ(f.id, 0x1000 + i);
      ASSERT_EQ(f.dlc, 3);
      ASSERT_EQ(f.data[0], static_cast<std::uint8_t>(i));
      ASSERT_EQ(f.data[1], static_cast<std::uint8_t>(i >> 8));
      ASSERT_EQ(f.data[2], 0xAB);
      // Kernel reception time, on CLOCK_MONOTONIC: inside the sending window (1 ms of slack
      // for the realtime -> monotonic offset, read separately) and never going back.
      ASSERT_GE(f.timestamp_ns, t_before - 1'000'000) << "frame " << i;
      ASSERT_LE(f.timestamp_ns, t_after + 1'000'000) << "frame " << i;
      ASSERT_GE(f.timestamp_ns, last_t);
      last_t = f.timestamp_ns;
    }
  }
  CanFrame extra;
  EXPECT_EQ(bus->receive(extra), IoResult::kWouldBlock);
  EXPECT_EQ(bus->counters().rx_ok, 1000u);
  EXPECT_EQ(bus->counters().rx_overflow, 0u);
}

TEST_F(SocketCanKernel, SentFramesReachThePeerBitExact) {
  auto bus = openBus();
  ASSERT_TRUE(bus);
  Peer peer(ifname_);
  ASSERT_EQ(bus->send(CanFrame::extended(0x1ABCDE, {1, 2, 3, 4, 5, 6, 7, 8})), IoResult::kOk);
  ASSERT_EQ(bus->send(CanFrame::standard(0x7FF, {})), IoResult::kOk);
  CanFrame rtr = CanFrame::standard(0x12, {});
  rtr.flags |= CanFrame::kFlagRtr;
  ASSERT_EQ(bus->send(rtr), IoResult::kOk);
  can_frame cf{};
  ASSERT_TRUE(peer.receive(cf, 1000));
  EXPECT_EQ(cf.can_id, CAN_EFF_FLAG | 0x1ABCDEu);
  ASSERT_EQ(cf.len, 8);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(cf.data[i], i + 1);
  ASSERT_TRUE(peer.receive(cf, 1000));
  EXPECT_EQ(cf.can_id, 0x7FFu);
  EXPECT_EQ(cf.len, 0);
  ASSERT_TRUE(peer.receive(cf, 1000));
  EXPECT_EQ(cf.can_id, CAN_RTR_FLAG | 0x12u);
  EXPECT_EQ(bus->counters().tx_ok, 3u);
  // Our own frames are not looped back to us (CAN_RAW_RECV_OWN_MSGS stays off).
  CanFrame f;
  EXPECT_EQ(bus->receive(f), IoResult::kWouldBlock);
}

TEST_F(SocketCanKernel, FiltersPassOnlyMatchingIdsAndFormat) {
  SocketCanConfig config;
  config.filters = {{0x100, 0x7F0, false}, {0x155000, 0x1FFFF000, true}};
  auto bus = openBus(config);
  ASSERT_TRUE(bus);
  Peer peer(ifname_);
  peer.send(0x105, {1});                    // 11-bit, matches filter 1
  peer.send(0x205, {2});                    // 11-bit, no
  peer.send(CAN_EFF_FLAG | 0x105, {3});     // 29-bit with the same number: no (format differs)
  peer.send(CAN_EFF_FLAG | 0x155ABC, {4});  // 29-bit, matches filter 2
  peer.send(CAN_EFF_FLAG | 0x156ABC, {5});  // 29-bit, no
  peer.send(0x10F, {6});                    // 11-bit, matches filter 1
  std::vector<int> got;
  CanFrame f;
  while (receiveWithin1s(*bus, f) == IoResult::kOk) {
    got.push_back(f.data[0]);
    if (got.size() == 3) break;
  }
  EXPECT_EQ(got, (std::vector<int>{1, 4, 6}));
  EXPECT_EQ(bus->receive(f), IoResult::kWouldBlock);
}

TEST_F(SocketCanKernel, SilentBusTimesOut) {
  auto bus = openBus();
  ASSERT_TRUE(bus);
  EXPECT_EQ(bus->waitReadable(30'000'000), IoResult::kWouldBlock);
  CanFrame f;
  EXPECT_EQ(bus->receive(f), IoResult::kWouldBlock);
  EXPECT_EQ(bus->counters().rx_ok, 0u);
}

TEST_F(SocketCanKernel, ErrorFramesDriveStateAndBusOffRecovery) {
  SocketCanConfig config;
  config.bus_off_restart_ns = 1;  // request a restart at the first chance
  auto bus = openBus(config);
  ASSERT_TRUE(bus);
  Peer peer(ifname_);
  CanFrame f;

  peer.sendError(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE, 130, 5);
  EXPECT_EQ(receiveOnceReadable(*bus, f), IoResult::kWouldBlock);  // error frames are not data
  EXPECT_EQ(bus->state(), CanBusState::kErrorPassive);
  EXPECT_EQ(bus->counters().error_frames, 1u);
  EXPECT_EQ(bus->stats().last_error.tx_error_counter, 130);

  peer.sendError(CAN_ERR_BUSOFF);
  EXPECT_EQ(receiveOnceReadable(*bus, f), IoResult::kWouldBlock);
  EXPECT_EQ(bus->state(), CanBusState::kBusOff);
  EXPECT_EQ(bus->counters().bus_off_count, 1u);
  EXPECT_EQ(bus->send(CanFrame::extended(1, {1})), IoResult::kError);
  EXPECT_EQ(bus->counters().tx_rejected, 1u);

  // The driver asked the kernel to restart the controller (netlink IFLA_CAN_RESTART, as
  // `ip link set ... type can restart`); vcan has no controller and refuses.
  for (int i = 0; i < 50 && bus->stats().restart_failures == 0; ++i) {
    bus->waitReadable(5'000'000);
    bus->receive(f);
  }
  EXPECT_GE(bus->stats().restart_requests, 1u);
  EXPECT_GE(bus->stats().restart_failures, 1u);
  EXPECT_EQ(bus->stats().last_restart_errno, EOPNOTSUPP)
      << "restart refused with " << bus->stats().last_restart_errno;

  // A real controller reports its restart with CAN_ERR_RESTARTED.
  peer.sendError(CAN_ERR_RESTARTED);
  EXPECT_EQ(receiveOnceReadable(*bus, f), IoResult::kWouldBlock);
  EXPECT_EQ(bus->state(), CanBusState::kErrorActive);
  EXPECT_EQ(bus->send(CanFrame::extended(1, {1})), IoResult::kOk);
  EXPECT_EQ(bus->counters().bus_off_count, 1u);
  EXPECT_EQ(bus->counters().error_frames, 3u);
}

TEST_F(SocketCanKernel, ControllerOverflowReportIsCountedAsLostFrames) {
  auto bus = openBus();
  ASSERT_TRUE(bus);
  Peer peer(ifname_);
  peer.sendError(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW);
  CanFrame f;
  EXPECT_EQ(receiveOnceReadable(*bus, f), IoResult::kWouldBlock);
  EXPECT_EQ(bus->stats().controller_overflows, 1u);
  EXPECT_EQ(bus->counters().rx_overflow, 1u);
  EXPECT_EQ(bus->state(), CanBusState::kErrorActive);
}

TEST_F(SocketCanKernel, FullReceiveBufferDropsAreCounted) {
  SocketCanConfig config;
  config.receive_buffer_bytes = 1;  // the kernel's minimum: a few frames
  auto bus = openBus(config);
  ASSERT_TRUE(bus);
  Peer peer(ifname_);
  constexpr int kSent = 500;
  for (int i = 0; i < kSent; ++i) peer.send(CAN_EFF_FLAG | 7, {static_cast<std::uint8_t>(i)});
  CanFrame f;
  std::uint64_t received = 0;
  while (bus->receive(f) == IoResult::kOk) ++received;
  EXPECT_GT(received, 0u);
  EXPECT_LT(received, static_cast<std::uint64_t>(kSent));
  // The kernel reports the drop count (SO_RXQ_OVFL) with the next frame it queues: once one
  // more arrives, nothing goes unaccounted.
  peer.send(CAN_EFF_FLAG | 7, {0xFF});
  ASSERT_EQ(receiveWithin1s(*bus, f), IoResult::kOk);
  ++received;
  EXPECT_EQ(f.data[0], 0xFF);
  EXPECT_EQ(received + bus->stats().socket_drops, static_cast<std::uint64_t>(kSent + 1));
  EXPECT_EQ(bus->counters().rx_overflow, bus->stats().socket_drops);
}

TEST_F(SocketCanKernel, FullTransmitQueueIsCountedAndNeverBlocks) {
  auto bus = openBus();
  ASSERT_TRUE(bus);
  // vcan transmits instantly; a token-bucket qdisc of 16 frames, drained at 8 kbit/s, makes
  // the interface queue fill as on a saturated bus, so the kernel answers ENOBUFS.
  ASSERT_EQ(shell("tc qdisc add dev " + ifname_ + " root tbf rate 8kbit burst 64 limit 256"), 0);
  int ok = 0;
  int would_block = 0;
  for (int i = 0; i < 200; ++i) {
    const IoResult r = bus->send(CanFrame::extended(0x42, {1, 2, 3, 4, 5, 6, 7, 8}));
    if (r == IoResult::kOk) ++ok;
    if (r == IoResult::kWouldBlock) ++would_block;
    ASSERT_NE(r, IoResult::kError) << "frame " << i << ": errno " << bus->stats().last_errno;
  }
  EXPECT_EQ(shell("tc qdisc del dev " + ifname_ + " root"), 0);
  EXPECT_GT(ok, 0);
  EXPECT_GT(would_block, 0);
  EXPECT_EQ(bus->stats().tx_no_buffer, static_cast<std::uint64_t>(would_block));
  EXPECT_EQ(bus->counters().tx_rejected, static_cast<std::uint64_t>(would_block));
  EXPECT_EQ(bus->counters().tx_ok, static_cast<std::uint64_t>(ok));
}

TEST_F(SocketCanKernel, InterfaceDownIsAnErrorNotABlock) {
  auto bus = openBus();
  ASSERT_TRUE(bus);
  ASSERT_EQ(shell("ip link set down " + ifname_), 0);
  const IoResult r = bus->send(CanFrame::extended(1, {1}));
  EXPECT_EQ(shell("ip link set up " + ifname_), 0);
  EXPECT_EQ(r, IoResult::kError);
  EXPECT_EQ(bus->stats().last_errno, ENETDOWN);
  EXPECT_EQ(bus->send(CanFrame::extended(1, {1})), IoResult::kOk);
}

TEST_F(SocketCanKernel, CansendIsReceived) {
  auto bus = openBus();
  ASSERT_TRUE(bus);
  ASSERT_EQ(shell("cansend " + ifname_ + " 1F334455#DEADBEEF"), 0);
  ASSERT_EQ(shell("cansend " + ifname_ + " 123#"), 0);
  CanFrame f;
  ASSERT_EQ(receiveWithin1s(*bus, f), IoResult::kOk);
  EXPECT_TRUE(f.isExtended());
  EXPECT_EQ(f.id, 0x1F334455u);
  ASSERT_EQ(f.dlc, 4);
  EXPECT_EQ(f.data[0], 0xDE);
  EXPECT_EQ(f.data[3], 0xEF);
  ASSERT_EQ(receiveWithin1s(*bus, f), IoResult::kOk);
  EXPECT_FALSE(f.isExtended());
  EXPECT_EQ(f.id, 0x123u);
  EXPECT_EQ(f.dlc, 0);
}

TEST_F(SocketCanKernel, CandumpSeesWhatWeSend) {
  auto bus = openBus();
  ASSERT_TRUE(bus);
  // candump -n 3 exits after three frames. When it starts listening is unknown, so frames
  // with a running counter are sent until it has seen three; those must be consecutive and
  // bit-exact. -T: give up after 5 s of silence.
  std::FILE* dump = ::popen(("candump -L -n 3 -T 5000 " + ifname_).c_str(), "r");
  ASSERT_NE(dump, nullptr);
  const int dump_fd = ::fileno(dump);
  std::string out;
  bool eof = false;
  for (int i = 0; i < 500 && !eof; ++i) {
    ASSERT_EQ(bus->send(CanFrame::extended(0x10203, {0xC0, static_cast<std::uint8_t>(i)})),
              IoResult::kOk);
    pollfd p{dump_fd, POLLIN, 0};
    while (::poll(&p, 1, 10) == 1) {
      char buf[512];
      const ssize_t n = ::read(dump_fd, buf, sizeof buf);
      if (n <= 0) {
        eof = true;
        break;
      }
      out.append(buf, static_cast<std::size_t>(n));
    }
  }
  EXPECT_TRUE(eof) << "candump did not exit after 3 frames";
  EXPECT_EQ(::pclose(dump), 0);
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < out.size();) {
    const std::size_t nl = out.find('\n', at);
    lines.push_back(out.substr(at, nl == std::string::npos ? std::string::npos : nl - at));
    at = nl == std::string::npos ? out.size() : nl + 1;
  }
  ASSERT_EQ(lines.size(), 3u);
  int first = -1;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    // "(1700000000.123456) vcan0 00010203#C0NN"
    unsigned counter = 0;
    char iface[32] = {};
    ASSERT_EQ(std::sscanf(lines[k].c_str(), "(%*f) %31s 00010203#C0%2x", iface, &counter), 2)
        << lines[k];
    EXPECT_EQ(ifname_, iface);
    if (k == 0) first = static_cast<int>(counter);
    EXPECT_EQ(static_cast<int>(counter), first + static_cast<int>(k)) << lines[k];
  }
}

}  // namespace
}  // namespace ssl::drivers
