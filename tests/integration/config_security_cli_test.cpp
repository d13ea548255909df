// auv-homing refuses to start on configuration files others can change, as a user meets it.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

const std::string kSource = SSL_SOURCE_DIR;

struct Ran {
  int status = -1;
  std::string out;  // stdout and stderr
};

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) {
    s.replace(at, from.size(), to);
  }
  return s;
}

// A directory of the test's own with copies of the shipped configurations (their relative
// paths made absolute, the simulator's world copied beside them), all mode 0644.
class ConfigSecurityCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::path(::testing::TempDir()) /
           (std::string("config_security_") +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    world_ = dir_ / "tank.yaml";
    sim_ = dir_ / "auv-homing.yaml";
    vehicle_ = dir_ / "auv-homing-vehicle.yaml";
    write(world_, readText(kSource + "/sim/config/tank.yaml"));
    std::string sim = readText(kSource + "/config/auv-homing.yaml");
    sim = replaceAll(sim, "../sim/config/tank.yaml", world_.string());
    sim = replaceAll(sim, "../sim/config/", kSource + "/sim/config/");
    sim = replaceAll(sim, "../data/", kSource + "/data/");  // camera.calibration
    write(sim_, sim);
    write(vehicle_, replaceAll(readText(kSource + "/config/auv-homing-vehicle.yaml"), "../data/",
                               kSource + "/data/"));
  }
  void TearDown() override { fs::remove_all(dir_); }

  static void write(const fs::path& p, const std::string& text) {
    std::ofstream(p) << text;
    ASSERT_EQ(::chmod(p.c_str(), 0644), 0);
  }

  [[nodiscard]] Ran run(const std::string& args) const {
    const fs::path log = dir_ / "log.txt";
    const std::string cmd =
        std::string(SSL_AUV_HOMING) + " " + args + " > '" + log.string() + "' 2>&1";
    Ran r;
    const int raw = std::system(cmd.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = readText(log);
    return r;
  }

  fs::path dir_, world_, sim_, vehicle_;
};

TEST_F(ConfigSecurityCli, TrustedFilesStart) {
  const Ran r = run("--config '" + sim_.string() + "' --check-config");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find(": OK (hal: sim"), std::string::npos) << r.out;
  const Ran v = run("--config '" + vehicle_.string() + "' --check-config");
  EXPECT_EQ(v.status, 0) << v.out;
}

TEST_F(ConfigSecurityCli, AConfigurationWritableByOthersStopsTheStart) {
  ASSERT_EQ(::chmod(sim_.c_str(), 0666), 0);
  const Ran r = run("--config '" + sim_.string() + "' --check-config");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("auv-homing: refusing to start: " + sim_.string() +
                       ": writable by others (mode 0666)"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("fix: chmod o-w " + sim_.string()), std::string::npos) << r.out;
  // Not only --check-config: the run itself.
  const Ran run_it = run("--config '" + sim_.string() + "' --lockstep --duration 1 --quiet");
  EXPECT_EQ(run_it.status, 1) << run_it.out;
  EXPECT_EQ(run_it.out.find("auv-homing: ran"), std::string::npos) << run_it.out;
}

TEST_F(ConfigSecurityCli, AFileItNamesWritableByOthersStopsTheStart) {
  ASSERT_EQ(::chmod(world_.c_str(), 0646), 0);
  const Ran r = run("--config '" + sim_.string() + "' --check-config");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("auv-homing: refusing to start: sim.world: " + world_.string() +
                       ": writable by others (mode 0646)"),
            std::string::npos)
      << r.out;
  // The same file given on the command line.
  const Ran w =
      run("--config '" + sim_.string() + "' --world '" + world_.string() + "' --check-config");
  EXPECT_EQ(w.status, 1) << w.out;
}

// The development escape: on the simulator, a warning naming the file; never on the vehicle.
TEST_F(ConfigSecurityCli, InsecureFilesIsForTheSimulatorOnly) {
  ASSERT_EQ(::chmod(sim_.c_str(), 0666), 0);
  const Ran r = run("--config '" + sim_.string() + "' --check-config --insecure-files");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("auv-homing: warning (--insecure-files): " + sim_.string() +
                       ": writable by others"),
            std::string::npos)
      << r.out;
  ASSERT_EQ(::chmod(vehicle_.c_str(), 0666), 0);
  const Ran v = run("--config '" + vehicle_.string() + "' --check-config --insecure-files");
  EXPECT_EQ(v.status, 1) << v.out;
  EXPECT_NE(v.out.find("--insecure-files is for development on the simulator; refused with "
                       "hal: linux"),
            std::string::npos)
      << v.out;
}

TEST_F(ConfigSecurityCli, ADirectoryGivenAsTheConfigurationIsRefused) {
  const Ran r = run("--config '" + dir_.string() + "' --check-config");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find(dir_.string() + ": not a regular file (a directory)"), std::string::npos)
      << r.out;
}

}  // namespace
