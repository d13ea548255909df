// SocketCanBus: hal::CanBus on a Linux raw CAN socket (filters, error frames, timestamps).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/result.hpp"
#include "drivers/can_error_report.hpp"
#include "drivers/unique_fd.hpp"
#include "hal/can_bus.hpp"

namespace ssl::drivers {

// A receive filter: a frame passes when (frame_id & mask) == (id & mask) and its format
// (11 or 29 bit) is the filter's. Several filters are OR-ed, as in SocketCAN.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = true;  // DroneCAN uses 29-bit ids only
};

struct SocketCanConfig {
  std::string interface;           // network interface name: "can0", "vcan0"
  std::vector<CanFilter> filters;  // empty: every data frame
  // SO_RCVBUF in bytes (0: the system default, ~200 kB = ~1000 frames). Bigger rides out
  // longer stalls of the reading thread; the kernel doubles the value for its bookkeeping.
  int receive_buffer_bytes = 0;
  // A bus-off that the kernel does not end by itself (no restart-ms on the interface) is
  // ended by a netlink restart request (IFLA_CAN_RESTART, needs CAP_NET_ADMIN) this long
  // after it began, then again at most every restart interval. 0: never request.
  std::int64_t bus_off_restart_ns = 200'000'000;
};

// Counters beyond hal::CanBusCounters, for diagnostics.
struct SocketCanStats {
  std::uint64_t tx_no_buffer = 0;          // send(): ENOBUFS or EAGAIN (part of tx_rejected)
  std::uint64_t tx_errors = 0;             // send(): other errors (ENETDOWN...), returned as kError
  std::uint64_t rx_errors = 0;             // recvmsg() failures other than EAGAIN
  std::uint64_t socket_drops = 0;          // frames the kernel dropped: our receive buffer was full
  std::uint64_t controller_overflows = 0;  // controller RX overflow reports
  std::uint64_t restart_requests = 0;      // netlink restart requests sent
  std::uint64_t restart_failures = 0;      // requests refused (last_restart_errno says why)
  int last_restart_errno = 0;
  int last_errno = 0;         // the last send/receive errno other than EAGAIN/ENOBUFS
  CanErrorReport last_error;  // the last error frame received
};

// One raw socket bound to one interface. Non-blocking and single-threaded like hal::CanBus:
// neither send() nor receive() ever waits; waitReadable() is the only call that may sleep.
// Receive timestamps are the kernel's (SO_TIMESTAMPNS, taken when the frame reached the
// socket layer, CLOCK_REALTIME), shifted to CLOCK_MONOTONIC with the offset between the two
// clocks measured at read time: a step of the wall clock between reception and read shifts
// that one frame's timestamp by the step.
class SocketCanBus final : public hal::CanBus {
 public:
  // Opens and binds the socket; a missing interface or refused option is an Error naming
  // the interface and the call.
  static Result<std::unique_ptr<SocketCanBus>> open(const SocketCanConfig& config);

  hal::IoResult send(const hal::CanFrame& frame) override;
  hal::IoResult receive(hal::CanFrame& frame) override;
  [[nodiscard]] hal::CanBusState state() const override { return state_; }
  [[nodiscard]] hal::CanBusCounters counters() const override { return counters_; }

  // Sleeps until a frame (data or error) is pending or timeout_ns passed. kOk: readable.
  // NOLINTNEXTLINE(modernize-use-nodiscard): waiting without asking why is a normal use.
  hal::IoResult waitReadable(std::int64_t timeout_ns) const;
  [[nodiscard]] const SocketCanStats& stats() const { return stats_; }
  [[nodiscard]] int fd() const { return fd_.get(); }  // for an owner's epoll set
  [[nodiscard]] const std::string& interfaceName() const { return config_.interface; }

 private:
  SocketCanBus(SocketCanConfig config, UniqueFd fd, UniqueFd netlink, int ifindex);
  void onErrorFrame(const hal::CanFrame& frame, std::int64_t now_ns);
  void serviceBusOff(std::int64_t now_ns);
  void readRestartReplies();

  SocketCanConfig config_;
  UniqueFd fd_;
  UniqueFd netlink_;  // NETLINK_ROUTE, for restart requests; invalid if it could not open
  int ifindex_;
  hal::CanBusState state_ = hal::CanBusState::kErrorActive;
  hal::CanBusCounters counters_;
  SocketCanStats stats_;
  std::int64_t last_rx_ns_ = 0;  // the last receive stamp handed out (monotonic ns)
  std::uint32_t last_drop_count_ = 0;
  std::int64_t next_restart_ns_ = 0;
  std::uint32_t netlink_seq_ = 0;
};

}  // namespace ssl::drivers
