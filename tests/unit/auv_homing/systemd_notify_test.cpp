// Tests of the sd_notify wrappers against a real unix datagram socket set as NOTIFY_SOCKET.
#include "auv_homing/systemd_notify.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "notify_socket.hpp"

namespace ssl::auv_homing::systemd {
namespace {

// A datagram socket bound where systemd's would be, standing in for PID 1; receive() is the
// next datagram, or "<none>" if nothing is waiting.
class FakeManager : public ssl::test::NotifySocket {
 public:
  explicit FakeManager(bool abstract) : NotifySocket(abstract) {}
  std::string receive() {
    return NotifySocket::receive(std::chrono::milliseconds(0)).value_or("<none>");
  }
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
