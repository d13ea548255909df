// Tests of the deployment files: the unit under systemd-analyze, the sysusers file, the install.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <string>

#include "config/service_config.hpp"

namespace ssl::auv_homing {
namespace {

namespace fs = std::filesystem;

const fs::path kSystemdDir = fs::path(SSL_SOURCE_DIR) / "systemd";

struct CommandResult {
  int status = -1;     // exit status, -1 if it did not exit normally
  std::string output;  // stdout and stderr
};

CommandResult run(const std::string& command) {
  CommandResult r;
  std::FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  std::size_t n = 0;
  while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) r.output.append(buf, n);
  const int status = ::pclose(p);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() / ("ssl-systemd-" + name)) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

// The unit with /usr/bin/auv-homing (not installed here) replaced by /bin/true, which
// systemd-analyze verify requires to exist, plus `extra` lines at the end of [Service]'s file.
fs::path testUnit(const TempDir& dir, const std::string& extra = "") {
  std::string unit = readText(kSystemdDir / "auv-homing.service");
  unit = std::regex_replace(unit, std::regex("/usr/bin/auv-homing"), "/bin/true");
  const fs::path path = dir.path() / "auv-homing.service";
  std::ofstream(path) << unit << extra;
  return path;
}

TEST(SystemdUnit, VerifiesWithoutAWord) {
  TempDir dir("verify");
  const CommandResult r = run("systemd-analyze verify " + testUnit(dir).string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(r.output, "");
}

// The check above can fail: systemd-analyze verify exits 0 on an unknown key but says so.
TEST(SystemdUnit, VerifyReportsWhatIsWrong) {
  TempDir dir("verify-bad");
  const CommandResult bogus = run("systemd-analyze verify " + testUnit(dir, "Bogus=1\n").string());
  EXPECT_NE(bogus.output.find("Unknown key 'Bogus'"), std::string::npos) << bogus.output;
  // The real ExecStart path, when the binary is not installed: refused.
  const fs::path real = dir.path() / "real" / "auv-homing.service";
  fs::create_directories(real.parent_path());
  fs::copy_file(kSystemdDir / "auv-homing.service", real);
  const CommandResult missing = run("systemd-analyze verify " + real.string());
  if (!fs::exists("/usr/bin/auv-homing")) {
    EXPECT_NE(missing.status, 0);
    EXPECT_NE(missing.output.find("/usr/bin/auv-homing is not executable"), std::string::npos)
        << missing.output;
  }
}

// What issue 6 asks of the unit, line by line.
TEST(SystemdUnit, HasWhatTheServiceNeeds) {
  const std::string unit = readText(kSystemdDir / "auv-homing.service");
  for (const char* line : {
           "Type=notify",
           "WatchdogSec=2s",
           "Restart=on-failure",
           "ExecStart=/usr/bin/auv-homing --config /etc/auv-homing/auv-homing.yaml",
           "LimitRTPRIO=90",
           "LimitMEMLOCK=infinity",
           "User=auv-homing",
           "SupplementaryGroups=video gpio",
           "CapabilityBoundingSet=\n",
           "NoNewPrivileges=yes",
           "ProtectSystem=strict",
           "ProtectHome=yes",
           "PrivateTmp=yes",
           "DevicePolicy=closed",
           "DeviceAllow=char-video4linux rw",
           "DeviceAllow=char-gpiochip rw",
           "RestrictAddressFamilies=AF_UNIX AF_NETLINK AF_CAN",
           "RestrictRealtime=no",
       }) {
    EXPECT_NE(unit.find(std::string("\n") + line), std::string::npos) << line;
  }
}

TEST(SystemdUnit, SecurityExposureIsLow) {
  TempDir dir("security");
  const CommandResult r = run("systemd-analyze security --offline=true " + testUnit(dir).string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m,
                                std::regex("Overall exposure level for auv-homing.service: "
                                           "([0-9.]+) ([A-Z]+)")))
      << r.output;
  std::cout << "[systemd] systemd-analyze security --offline=true: " << m[1] << " " << m[2] << "\n";
  // 0 is a unit that can do nothing, 10 one with no sandbox. What keeps it above 0 is what
  // the service needs: devices, CAN (netlink, AF_CAN), real-time scheduling, host network.
  EXPECT_LE(std::stod(m[1]), 2.0);
}

TEST(SystemdUnit, SysusersCreatesTheUserInItsGroups) {
  TempDir root("sysusers");
  fs::create_directories(root.path() / "etc");  // where it takes the passwd lock
  const CommandResult r = run("systemd-sysusers --root=" + root.path().string() + " " +
                              (kSystemdDir / "auv-homing.sysusers").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string passwd = readText(root.path() / "etc" / "passwd");
  const std::string group = readText(root.path() / "etc" / "group");
  EXPECT_TRUE(std::regex_search(passwd, std::regex("(^|\n)auv-homing:x:[0-9]+:[0-9]+:AUV homing "
                                                   "service \\(ssl-homing\\):/nonexistent:/usr/"
                                                   "sbin/nologin\n")))
      << passwd;
  EXPECT_TRUE(std::regex_search(group, std::regex("(^|\n)gpio:x:[0-9]+:auv-homing\n"))) << group;
  EXPECT_TRUE(std::regex_search(group, std::regex("(^|\n)video:x:[0-9]+:auv-homing\n"))) << group;
}

// cmake --install puts the unit, the user, the udev rule, the configuration and its samples
// where they belong, and the installed configuration loads (its paths point at the samples).
TEST(SystemdUnit, InstallPlacesEverythingAndTheConfigurationLoads) {
  TempDir prefix("install");
  for (const char* component : {"systemd", "config"}) {
    const CommandResult r =
        run(std::string(SSL_CMAKE_COMMAND) + " --install " + SSL_BINARY_DIR + " --prefix " +
            prefix.path().string() + " --component " + component);
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const fs::path& p = prefix.path();
  for (const fs::path rel :
       {"lib/systemd/system/auv-homing.service", "lib/sysusers.d/auv-homing.conf",
        "lib/udev/rules.d/60-auv-homing.rules", "etc/auv-homing/auv-homing.yaml",
        "share/auv-homing/cameras/default-640x480.yaml",
        "share/auv-homing/targets/a3-default.yaml"}) {
    EXPECT_TRUE(fs::exists(p / rel)) << rel;
  }
  EXPECT_EQ(readText(p / "lib/systemd/system/auv-homing.service"),
            readText(kSystemdDir / "auv-homing.service"));
  const auto c = config::loadServiceConfig((p / "etc/auv-homing/auv-homing.yaml").string());
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->hal, config::HalKind::kLinux);
  EXPECT_EQ(c->camera.calibration_path,
            (p / "share/auv-homing/cameras/default-640x480.yaml").string());
  EXPECT_EQ(c->target_path, (p / "share/auv-homing/targets/a3-default.yaml").string());
  // Installed 0644 (by root on the vehicle): auv-homing's start-up check lets them through.
  EXPECT_EQ(fs::status(p / "etc/auv-homing/auv-homing.yaml").permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                fs::perms::others_read);
  const Status trusted =
      config::checkTrustedFiles(config::inputFiles(*c), config::processFileTrust());
  EXPECT_TRUE(trusted.ok()) << trusted.error().message;
}

}  // namespace
}  // namespace ssl::auv_homing
