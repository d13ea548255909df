// NotifySocket: an AF_UNIX datagram socket standing in for systemd's, set as NOTIFY_SOCKET.
#pragma once

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ssl::test {

// Binds a fresh name and points NOTIFY_SOCKET at it (unset again, and a path removed, on
// destruction): a path under the temp directory, or with `abstract` a Linux abstract socket
// ("@name" in NOTIFY_SOCKET, as systemd also writes it). One at a time per process:
// NOTIFY_SOCKET is global.
class NotifySocket {
 public:
  explicit NotifySocket(bool abstract = false) {
    static std::atomic<int> serial{0};
    const std::string name =
        "ssl-notify-" + std::to_string(::getpid()) + "-" + std::to_string(serial++);
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    // Names are copied character by character, bounded by sun_path: g++ -O3 takes a memcpy
    // out of a std::string for one out of its bounds (-Wstringop-overflow, -Warray-bounds), a
    // false positive that fails the release preset.
    socklen_t len = sizeof(addr);
    std::string env;
    if (abstract) {
      // Abstract names start with a NUL byte; the length says where they end.
      const std::size_t n = std::min(name.size(), sizeof(addr.sun_path) - 1);
      for (std::size_t i = 0; i < n; ++i) addr.sun_path[1 + i] = name[i];
      len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + n);
      env = "@" + name;
    } else {
      path_ = (std::filesystem::temp_directory_path() / (name + ".sock")).string();
      std::filesystem::remove(path_);
      const std::size_t n = std::min(path_.size(), sizeof(addr.sun_path) - 1);  // NUL-ended
      for (std::size_t i = 0; i < n; ++i) addr.sun_path[i] = path_[i];
      env = path_;
    }
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), len) == 0;
    ::setenv("NOTIFY_SOCKET", env.c_str(), 1);
  }
  ~NotifySocket() {
    ::unsetenv("NOTIFY_SOCKET");
    if (fd_ >= 0) ::close(fd_);
    if (!path_.empty()) std::filesystem::remove(path_);
  }
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  [[nodiscard]] bool bound() const { return bound_; }

  // The next datagram within `timeout` (none: nullopt).
  std::optional<std::string> receive(std::chrono::milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return std::nullopt;
    char buf[4096];
    const ssize_t n = ::recv(fd_, buf, sizeof(buf), MSG_DONTWAIT);
    if (n < 0) return std::nullopt;
    return std::string(buf, static_cast<std::size_t>(n));
  }

  // Every datagram waiting now, oldest first (a datagram is queued when its send returns).
  std::vector<std::string> drain() {
    std::vector<std::string> out;
    while (std::optional<std::string> m = receive(std::chrono::milliseconds(0))) {
      out.push_back(*m);
    }
    return out;
  }

  // Waits up to `timeout` for `message`, dropping the others; true if it came.
  bool waitFor(const std::string& message, std::chrono::milliseconds timeout) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          end - std::chrono::steady_clock::now());
      if (left.count() <= 0) return false;
      const std::optional<std::string> m = receive(left);
      if (m && *m == message) return true;
    }
  }

 private:
  int fd_ = -1;
  bool bound_ = false;
  std::string path_;
};

}  // namespace ssl::test
