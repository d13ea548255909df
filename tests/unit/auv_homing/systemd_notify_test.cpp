// Tests of the sd_notify wrappers against a real unix datagram socket set as NOTIFY_SOCKET.
#include "auv_homing/systemd_notify.hpp"

#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

namespace ssl::auv_homing::systemd {
namespace {

// A datagram socket bound where systemd's would be, standing in for PID 1.
class FakeManager {
 public:
  // `abstract`: a Linux abstract socket ("@name" in NOTIFY_SOCKET), else a path.
  explicit FakeManager(bool abstract) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    const std::string name = "ssl-notify-test-" + std::to_string(::getpid());
    socklen_t len = 0;
    if (abstract) {
      // Abstract names start with a NUL byte; the length says where they end. Copied
      // character by character, bounded by sun_path (the name is ~25 bytes): g++ -O3 takes a
      // memcpy out of a std::string for one out of its bounds (-Wstringop-overflow,
      // -Warray-bounds), a false positive that fails the release preset.
      const std::size_t n = std::min(name.size(), sizeof(addr.sun_path) - 1);
      for (std::size_t i = 0; i < n; ++i) addr.sun_path[1 + i] = name[i];
      len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + n);
      env_ = "@" + name;
    } else {
      path_ = (std::filesystem::temp_directory_path() / (name + ".sock")).string();
      std::filesystem::remove(path_);
      const std::size_t n = std::min(path_.size(), sizeof(addr.sun_path) - 1);  // NUL-ended
      for (std::size_t i = 0; i < n; ++i) addr.sun_path[i] = path_[i];
      len = sizeof(addr);
      env_ = path_;
    }
    bound_ = ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), len) == 0;
    ::setenv("NOTIFY_SOCKET", env_.c_str(), 1);
  }
  ~FakeManager() {
    ::unsetenv("NOTIFY_SOCKET");
    ::close(fd_);
    if (!path_.empty()) std::filesystem::remove(path_);
  }
  FakeManager(const FakeManager&) = delete;
  FakeManager& operator=(const FakeManager&) = delete;

  [[nodiscard]] bool bound() const { return bound_; }
  // The next datagram, or "<none>" if nothing is waiting.
  std::string receive() {
    char buf[4096];
    const ssize_t n = ::recv(fd_, buf, sizeof(buf), MSG_DONTWAIT);
    if (n < 0) return "<none>";
    return {buf, static_cast<std::size_t>(n)};
  }

 private:
  int fd_ = -1;
  bool bound_ = false;
  std::string path_;
  std::string env_;
};

void expectSent(const Result<bool>& r) {
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_TRUE(*r);
}

TEST(SystemdNotify, EachCallSendsItsMessage) {
  FakeManager manager(false);
  ASSERT_TRUE(manager.bound());
  expectSent(ready());
  EXPECT_EQ(manager.receive(), "READY=1");
  expectSent(watchdog());
  EXPECT_EQ(manager.receive(), "WATCHDOG=1");
  expectSent(status("SEARCH, 0 landmarks"));
  EXPECT_EQ(manager.receive(), "STATUS=SEARCH, 0 landmarks");
  expectSent(stopping());
  EXPECT_EQ(manager.receive(), "STOPPING=1");
  EXPECT_EQ(manager.receive(), "<none>");
}

TEST(SystemdNotify, StatusIsOneLine) {
  FakeManager manager(false);
  ASSERT_TRUE(manager.bound());
  expectSent(status("camera lost\nreopening\r"));
  // A newline would start another assignment (here "reopening", which systemd would reject).
  EXPECT_EQ(manager.receive(), "STATUS=camera lost reopening ");
}

TEST(SystemdNotify, AbstractSocketsWork) {
  FakeManager manager(true);
  ASSERT_TRUE(manager.bound());
  expectSent(ready());
  EXPECT_EQ(manager.receive(), "READY=1");
}

TEST(SystemdNotify, WithoutNotifySocketNothingIsSent) {
  ::unsetenv("NOTIFY_SOCKET");
  for (const Result<bool>& r : {ready(), watchdog(), status("x"), stopping()}) {
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_FALSE(*r);
  }
}

TEST(SystemdNotify, ANotifySocketNobodyListensOnIsAnError) {
  const std::string path = (std::filesystem::temp_directory_path() / "ssl-notify-nobody").string();
  std::filesystem::remove(path);
  ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
  const Result<bool> r = ready();
  ::unsetenv("NOTIFY_SOCKET");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message.rfind("sd_notify(READY=1) failed: ENOENT", 0), 0U)
      << r.error().message;
}

TEST(SystemdNotify, WatchdogIntervalFollowsTheEnvironment) {
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
  EXPECT_FALSE(watchdogIntervalNs().has_value());

  ::setenv("WATCHDOG_USEC", "3000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  ASSERT_TRUE(watchdogIntervalNs().has_value());
  EXPECT_EQ(*watchdogIntervalNs(), 3'000'000'000);

  // Meant for another process (e.g. inherited by a child): not ours to ping.
  ::setenv("WATCHDOG_PID", std::to_string(::getpid() + 1).c_str(), 1);
  EXPECT_FALSE(watchdogIntervalNs().has_value());

  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  ::setenv("WATCHDOG_USEC", "not-a-number", 1);
  EXPECT_FALSE(watchdogIntervalNs().has_value());
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
}

}  // namespace
}  // namespace ssl::auv_homing::systemd
