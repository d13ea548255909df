// SocketCanBus: the can-utils sequence (socket, bind, filters, error mask, timestamps).
#include "drivers/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/netlink.h>
#include <linux/can/raw.h>
#include <linux/netlink.h>
#include <linux/rtnetlink.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <ctime>
#include <utility>

#include "drivers/sys_error.hpp"

namespace ssl::drivers {
namespace {

std::int64_t clockNs(clockid_t id) {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

Error sysError(const SocketCanConfig& c, const char* what, int error) {
  return Error{"CAN " + c.interface + ": " + what + ": " + errnoText(error)};
}

can_frame toSocketCan(const hal::CanFrame& f) {
  can_frame cf{};
  cf.can_id = f.id & (f.isExtended() ? CAN_EFF_MASK : CAN_SFF_MASK);
  if (f.isExtended()) cf.can_id |= CAN_EFF_FLAG;
  if (f.isRtr()) cf.can_id |= CAN_RTR_FLAG;
  cf.len = f.dlc;
  std::copy_n(f.data.begin(), std::min<std::size_t>(f.dlc, CAN_MAX_DLEN), cf.data);
  return cf;
}

hal::CanFrame fromSocketCan(const can_frame& cf, std::int64_t t_ns) {
  hal::CanFrame f;
  if ((cf.can_id & CAN_ERR_FLAG) != 0) {
    f.flags = hal::CanFrame::kFlagError;
    f.id = cf.can_id & CAN_ERR_MASK;
  } else if ((cf.can_id & CAN_EFF_FLAG) != 0) {
    f.flags = hal::CanFrame::kFlagExtended;
    f.id = cf.can_id & CAN_EFF_MASK;
  } else {
    f.id = cf.can_id & CAN_SFF_MASK;
  }
  if ((cf.can_id & CAN_RTR_FLAG) != 0) f.flags |= hal::CanFrame::kFlagRtr;
  f.dlc = std::min<std::uint8_t>(cf.len, CAN_MAX_DLEN);
  std::copy_n(cf.data, f.dlc, f.data.begin());
  f.timestamp_ns = t_ns;
  return f;
}

// A netlink structure at `p` inside a byte buffer aligned for it (alignas(nlmsghdr) on the
// buffers, every offset NLMSG_ALIGN-ed to 4). Through void*: a cast from char* reads as an
// alignment increase to -Wcast-align where int needs 4 bytes and char 1 (32-bit ARM).
template <typename T>
T* netlinkAt(char* p) {
  return static_cast<T*>(static_cast<void*>(p));
}
template <typename T>
const T* netlinkAt(const char* p) {
  return static_cast<const T*>(static_cast<const void*>(p));
}

// Appends one rtattr to a netlink message in `buf` (NLMSG_ALIGN-ed). Returns its offset.
std::size_t addAttr(std::array<char, 256>& buf, nlmsghdr* h, unsigned short type, const void* data,
                    std::size_t len) {
  const std::size_t at = NLMSG_ALIGN(h->nlmsg_len);
  auto* rta = netlinkAt<rtattr>(buf.data() + at);
  rta->rta_type = type;
  rta->rta_len = static_cast<unsigned short>(RTA_LENGTH(len));
  if (len > 0) std::memcpy(RTA_DATA(rta), data, len);
  h->nlmsg_len = static_cast<std::uint32_t>(at + RTA_ALIGN(rta->rta_len));
  return at;
}

void closeNest(std::array<char, 256>& buf, const nlmsghdr* h, std::size_t at) {
  auto* rta = netlinkAt<rtattr>(buf.data() + at);
  rta->rta_len = static_cast<unsigned short>(h->nlmsg_len - at);
}

}  // namespace

Result<std::unique_ptr<SocketCanBus>> SocketCanBus::open(const SocketCanConfig& config) {
  if (config.interface.empty() || config.interface.size() >= IFNAMSIZ) {
    return Error{"CAN interface name '" + config.interface + "' is empty or too long"};
  }
  UniqueFd fd(::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW));
  if (!fd.valid()) return sysError(config, "socket(PF_CAN, SOCK_RAW, CAN_RAW)", errno);
  const unsigned ifindex = ::if_nametoindex(config.interface.c_str());
  if (ifindex == 0) return sysError(config, "no such interface (if_nametoindex)", errno);

  const auto set_opt = [&fd](int level, int name, const void* value, socklen_t len) {
    return ::setsockopt(fd.get(), level, name, value, len) == 0 ? 0 : errno;
  };
  if (!config.filters.empty()) {
    std::vector<can_filter> filters;  // start-up only
    for (const CanFilter& f : config.filters) {
      can_filter kf{};
      kf.can_id = f.id | (f.extended ? CAN_EFF_FLAG : 0u);
      // The format bit is always compared, so an 11-bit filter never matches a 29-bit id.
      kf.can_mask = f.mask | CAN_EFF_FLAG | CAN_RTR_FLAG;
      filters.push_back(kf);
    }
    if (int e = set_opt(SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                        static_cast<socklen_t>(filters.size() * sizeof(can_filter)))) {
      return sysError(config, "setsockopt(CAN_RAW_FILTER)", e);
    }
  }
  // Every error class: state changes (bus-off, passive) are what the failsafe needs, and the
  // rest is counted. Bus errors can flood, but each one is only a counter increment here.
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  if (int e = set_opt(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask)) {
    return sysError(config, "setsockopt(CAN_RAW_ERR_FILTER)", e);
  }
  const int on = 1;
  if (int e = set_opt(SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on)) {
    return sysError(config, "setsockopt(SO_TIMESTAMPNS)", e);
  }
  if (int e = set_opt(SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on)) {
    return sysError(config, "setsockopt(SO_RXQ_OVFL)", e);
  }
  if (config.receive_buffer_bytes > 0) {
    if (int e = set_opt(SOL_SOCKET, SO_RCVBUF, &config.receive_buffer_bytes, sizeof(int))) {
      return sysError(config, "setsockopt(SO_RCVBUF)", e);
    }
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(ifindex);
  if (::bind(fd.get(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    return sysError(config, "bind", errno);
  }
  // Optional: without it a bus-off waits for the kernel's own restart (restart-ms).
  UniqueFd netlink(::socket(AF_NETLINK, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, NETLINK_ROUTE));
  return std::unique_ptr<SocketCanBus>(
      new SocketCanBus(config, std::move(fd), std::move(netlink), static_cast<int>(ifindex)));
}

SocketCanBus::SocketCanBus(SocketCanConfig config, UniqueFd fd, UniqueFd netlink, int ifindex)
    : config_(std::move(config)),
      fd_(std::move(fd)),
      netlink_(std::move(netlink)),
      ifindex_(ifindex) {}

hal::IoResult SocketCanBus::send(const hal::CanFrame& frame) {
  if (frame.dlc > hal::CanFrame::kMaxDlc || frame.isError()) {
    ++counters_.tx_rejected;  // a caller bug: never put on the wire
    return hal::IoResult::kError;
  }
  if (state_ == hal::CanBusState::kBusOff) {
    ++counters_.tx_rejected;
    return hal::IoResult::kError;
  }
  const can_frame cf = toSocketCan(frame);
  const ssize_t n = retryOnEintr([&] { return ::send(fd_.get(), &cf, sizeof cf, MSG_DONTWAIT); });
  if (n == static_cast<ssize_t>(sizeof cf)) {
    ++counters_.tx_ok;
    return hal::IoResult::kOk;
  }
  const int e = n < 0 ? errno : EIO;
  ++counters_.tx_rejected;
  // ENOBUFS: the interface's queue is full (the usual case on a busy or dead bus);
  // EAGAIN: our socket's send buffer is. Either way, try next cycle; never wait.
  if (e == ENOBUFS || e == EAGAIN) {
    ++stats_.tx_no_buffer;
    return hal::IoResult::kWouldBlock;
  }
  ++stats_.tx_errors;
  stats_.last_errno = e;
  return hal::IoResult::kError;
}

hal::IoResult SocketCanBus::receive(hal::CanFrame& frame) {
  // A burst of error frames is consumed here, bounded so one call stays short.
  constexpr int kMaxFramesPerCall = 64;
  std::int64_t now_ns = 0;
  for (int i = 0; i < kMaxFramesPerCall; ++i) {
    can_frame cf{};
    iovec iov{&cf, sizeof cf};
    alignas(cmsghdr)
        std::array<char, CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))>
            control{};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control.data();
    msg.msg_controllen = control.size();
    const ssize_t n = retryOnEintr([&] { return ::recvmsg(fd_.get(), &msg, MSG_DONTWAIT); });
    if (n < 0) {
      if (errno == EAGAIN || errno == EWOULDBLOCK) break;
      ++stats_.rx_errors;
      stats_.last_errno = errno;
      return hal::IoResult::kError;  // ENETDOWN: the interface went down
    }
    if (n != static_cast<ssize_t>(sizeof cf)) {
      ++stats_.rx_errors;  // CAN FD frames are not enabled, so this does not happen
      continue;
    }
    now_ns = clockNs(CLOCK_MONOTONIC);
    std::int64_t t_ns = now_ns;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level != SOL_SOCKET) continue;
      if (c->cmsg_type == SCM_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
        const std::int64_t rx_real_ns =
            static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
        // The realtime -> monotonic offset from a bracketed read (realtime, monotonic,
        // realtime): a preemption between two reads would otherwise move the offset by as
        // much as it lasted (0.24 ms seen under qemu TCG), and stamps could run backwards.
        const std::int64_t real0 = clockNs(CLOCK_REALTIME);
        const std::int64_t mono = clockNs(CLOCK_MONOTONIC);
        const std::int64_t real1 = clockNs(CLOCK_REALTIME);
        t_ns = rx_real_ns + (mono - (real0 + (real1 - real0) / 2));
      } else if (c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t drops = 0;
        std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
        // A running count since the socket opened (wraps at 2^32: unsigned difference).
        const std::uint32_t delta = drops - last_drop_count_;
        last_drop_count_ = drops;
        stats_.socket_drops += delta;
        counters_.rx_overflow += delta;
      }
    }
    // Stamps never run backwards (a realtime clock step, or what is left of the offset's
    // jitter) and never lie in the future.
    t_ns = std::min(std::max(t_ns, last_rx_ns_), std::max(now_ns, last_rx_ns_));
    last_rx_ns_ = t_ns;
    frame = fromSocketCan(cf, t_ns);
    if (frame.isError()) {
      onErrorFrame(frame, now_ns);
      continue;
    }
    ++counters_.rx_ok;
    // Frames flow again: a bus-off the kernel restarted without telling us is over.
    if (state_ == hal::CanBusState::kBusOff) state_ = hal::CanBusState::kErrorActive;
    return hal::IoResult::kOk;
  }
  if (state_ == hal::CanBusState::kBusOff)
    serviceBusOff(now_ns != 0 ? now_ns : clockNs(CLOCK_MONOTONIC));
  return hal::IoResult::kWouldBlock;
}

void SocketCanBus::onErrorFrame(const hal::CanFrame& frame, std::int64_t now_ns) {
  ++counters_.error_frames;
  stats_.last_error = decodeCanErrorFrame(frame);
  if (stats_.last_error.rx_overflow) {
    ++stats_.controller_overflows;
    ++counters_.rx_overflow;
  }
  const auto next = stats_.last_error.impliedState();
  if (!next) return;
  if (*next == hal::CanBusState::kBusOff && state_ != hal::CanBusState::kBusOff) {
    ++counters_.bus_off_count;
    next_restart_ns_ = now_ns + config_.bus_off_restart_ns;
  }
  state_ = *next;
}

void SocketCanBus::serviceBusOff(std::int64_t now_ns) {
  readRestartReplies();
  if (config_.bus_off_restart_ns <= 0 || !netlink_.valid() || now_ns < next_restart_ns_) return;
  next_restart_ns_ = now_ns + config_.bus_off_restart_ns;
  // RTM_NEWLINK { ifinfomsg, IFLA_LINKINFO { IFLA_INFO_KIND "can", IFLA_INFO_DATA {
  // IFLA_CAN_RESTART = 1 } } }: what `ip link set can0 type can restart` sends.
  alignas(nlmsghdr) std::array<char, 256> buf{};
  auto* h = netlinkAt<nlmsghdr>(buf.data());
  h->nlmsg_len = NLMSG_LENGTH(sizeof(ifinfomsg));
  h->nlmsg_type = RTM_NEWLINK;
  h->nlmsg_flags = NLM_F_REQUEST | NLM_F_ACK;
  h->nlmsg_seq = ++netlink_seq_;
  auto* ifi = netlinkAt<ifinfomsg>(buf.data() + NLMSG_HDRLEN);
  ifi->ifi_family = AF_UNSPEC;
  ifi->ifi_index = ifindex_;
  const std::size_t linkinfo = addAttr(buf, h, IFLA_LINKINFO, nullptr, 0);
  addAttr(buf, h, IFLA_INFO_KIND, "can", 4);
  const std::size_t data = addAttr(buf, h, IFLA_INFO_DATA, nullptr, 0);
  const std::uint32_t restart = 1;
  addAttr(buf, h, IFLA_CAN_RESTART, &restart, sizeof restart);
  closeNest(buf, h, data);
  closeNest(buf, h, linkinfo);
  sockaddr_nl kernel{};
  kernel.nl_family = AF_NETLINK;
  ++stats_.restart_requests;
  if (::sendto(netlink_.get(), buf.data(), h->nlmsg_len, MSG_DONTWAIT,
               reinterpret_cast<const sockaddr*>(&kernel), sizeof kernel) < 0) {
    ++stats_.restart_failures;
    stats_.last_restart_errno = errno;
  }
}

void SocketCanBus::readRestartReplies() {
  if (!netlink_.valid()) return;
  alignas(nlmsghdr) std::array<char, 512> buf{};
  for (;;) {
    const ssize_t n = ::recv(netlink_.get(), buf.data(), buf.size(), MSG_DONTWAIT);
    if (n <= 0) return;
    // NLMSG_DATA / NLMSG_NEXT spelled out: the macros use C casts.
    std::size_t at = 0;
    const auto len = static_cast<std::size_t>(n);
    while (at + NLMSG_HDRLEN <= len) {
      const std::size_t at_h = at;
      const auto* h = netlinkAt<nlmsghdr>(buf.data() + at_h);
      if (h->nlmsg_len < NLMSG_HDRLEN || at + h->nlmsg_len > len) break;
      at += NLMSG_ALIGN(h->nlmsg_len);
      if (h->nlmsg_type != NLMSG_ERROR || h->nlmsg_len < NLMSG_LENGTH(sizeof(nlmsgerr))) continue;
      const auto* err = netlinkAt<nlmsgerr>(buf.data() + at_h + NLMSG_HDRLEN);
      if (err->error != 0) {  // 0 is the ACK of an accepted request
        ++stats_.restart_failures;
        stats_.last_restart_errno = -err->error;
      }
    }
  }
}

hal::IoResult SocketCanBus::waitReadable(std::int64_t timeout_ns) const {
  pollfd p{fd_.get(), POLLIN, 0};
  timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000),
              static_cast<long>(timeout_ns % 1'000'000'000)};
  const int r = retryOnEintr([&] { return ::ppoll(&p, 1, &ts, nullptr); });
  if (r < 0 || (p.revents & (POLLERR | POLLNVAL)) != 0) return hal::IoResult::kError;
  return r == 0 ? hal::IoResult::kWouldBlock : hal::IoResult::kOk;
}

}  // namespace ssl::drivers
