// Tests of the start-up checks on configuration files: trust (owner, write bits), readFile.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "config/file_security.hpp"
#include "config/service_config.hpp"
#include "yaml/read_file.hpp"

namespace ssl::config {
namespace {

namespace fs = std::filesystem;

// A file of `size` bytes in the test's own directory, with mode `mode`.
class TempFile {
 public:
  TempFile(const std::string& name, mode_t mode, std::size_t size = 16) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(::testing::TempDir()) / (std::string("config_files_") + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    path_ = (dir_ / name).string();
    std::ofstream(path_, std::ios::binary) << std::string(size, '#');
    EXPECT_EQ(::chmod(path_.c_str(), mode), 0);
  }
  ~TempFile() { fs::remove_all(dir_); }
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const fs::path& dir() const { return dir_; }

 private:
  fs::path dir_;
  std::string path_;
};

// The process's own trust, with a group lookup the test decides.
FileTrust trustWithGroup(bool group_is_private) {
  FileTrust t;
  t.euid = ::geteuid();
  t.group_is_private = [group_is_private](gid_t, uid_t) { return group_is_private; };
  return t;
}

TEST(FileTrust, OwnFileWritableOnlyByItsOwnerIsTrusted) {
  for (const mode_t mode : {0644, 0600, 0444, 0640}) {
    TempFile f("auv-homing.yaml", mode);
    const Status s = checkTrustedFile(f.path(), trustWithGroup(false));
    EXPECT_TRUE(s.ok()) << std::oct << mode << ": " << s.error().message;
  }
}

TEST(FileTrust, WritableByOthersIsRefusedWithTheFix) {
  TempFile f("auv-homing.yaml", 0646);
  // Even when the group is harmless: others are anyone.
  const Status s = checkTrustedFile(f.path(), trustWithGroup(true));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, f.path() +
                                   ": writable by others (mode 0646): anyone on this machine can "
                                   "change what the service does; fix: chmod o-w " +
                                   f.path());
}

TEST(FileTrust, WritableByAGroupWithOtherMembersIsRefusedWithTheFix) {
  TempFile f("cam.yaml", 0664);
  const Status s = checkTrustedFile(f.path(), trustWithGroup(false));
  ASSERT_FALSE(s.ok());
  const std::string& m = s.error().message;
  EXPECT_EQ(m.rfind(f.path() + ": writable by group ", 0), 0U) << m;
  EXPECT_NE(m.find("(mode 0664), which is not its owner's private group"), std::string::npos) << m;
  EXPECT_NE(m.find("fix: chmod g-w " + f.path()), std::string::npos) << m;
}

// A checkout under umask 002 in a user-private group (Debian's scheme): group-writable, but
// only by its owner.
TEST(FileTrust, WritableByTheOwnersPrivateGroupIsTrusted) {
  TempFile f("cam.yaml", 0664);
  EXPECT_TRUE(checkTrustedFile(f.path(), trustWithGroup(true)).ok());
}

TEST(FileTrust, OwnedByAnotherUserIsRefusedWithTheFix) {
  TempFile f("target.yaml", 0644);
  // The file belongs to this process's user; a service running as another one must refuse
  // it (unless this user is root, whose files every service may trust).
  const uid_t me = ::geteuid();
  FileTrust t = trustWithGroup(false);
  t.euid = me + 4242;
  const Status s = checkTrustedFile(f.path(), t);
  if (me == 0) {
    EXPECT_TRUE(s.ok()) << s.error().message;
    return;
  }
  ASSERT_FALSE(s.ok());
  const std::string& m = s.error().message;
  EXPECT_EQ(m.rfind(f.path() + ": owned by uid " + std::to_string(me) + " (", 0), 0U) << m;
  EXPECT_NE(m.find("neither root nor the service's user (uid " + std::to_string(me + 4242)),
            std::string::npos)
      << m;
  EXPECT_NE(m.find("fix: chown root " + f.path()), std::string::npos) << m;
}

// As root, hand the file to another user: root must not read a file a user can change.
TEST(FileTrust, OwnedByAnotherUserIsRefusedEvenForRoot) {
  TempFile f("target.yaml", 0644);
  const uid_t other = 65534;  // nobody
  if (::chown(f.path().c_str(), other, static_cast<gid_t>(-1)) != 0) {
    // Not root: the ownership rule is covered by OwnedByAnotherUserIsRefusedWithTheFix.
    ASSERT_NE(::geteuid(), 0U);
    FileTrust t = trustWithGroup(false);
    t.euid = ::geteuid() + 1;
    EXPECT_FALSE(checkTrustedFile(f.path(), t).ok());
    return;
  }
  FileTrust t = trustWithGroup(false);
  t.euid = 0;
  const Status s = checkTrustedFile(f.path(), t);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find(": owned by uid 65534 ("), std::string::npos)
      << s.error().message;
  EXPECT_NE(s.error().message.find("uid 0, root)"), std::string::npos) << s.error().message;
}

TEST(FileTrust, AMissingFileIsNamed) {
  const Status s = checkTrustedFile("/nonexistent/auv-homing.yaml", trustWithGroup(false));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message,
            "/nonexistent/auv-homing.yaml: cannot check its permissions: No such file or "
            "directory");
}

// A symbolic link is judged by the file it leads to (the one read).
TEST(FileTrust, ASymbolicLinkIsJudgedByItsTarget) {
  TempFile f("real.yaml", 0666);
  const std::string link = (f.dir() / "link.yaml").string();
  fs::create_symlink(f.path(), link);
  EXPECT_FALSE(checkTrustedFile(link, trustWithGroup(false)).ok());
  ASSERT_EQ(::chmod(f.path().c_str(), 0644), 0);
  EXPECT_TRUE(checkTrustedFile(link, trustWithGroup(false)).ok());
}

TEST(FileTrust, TheFirstRefusalNamesItsField) {
  TempFile good("auv-homing.yaml", 0644);
  const std::string bad = (good.dir() / "cam.yaml").string();
  std::ofstream(bad) << "x";
  ASSERT_EQ(::chmod(bad.c_str(), 0666), 0);
  const Status s =
      checkTrustedFiles({{"", good.path()}, {"camera.calibration", bad}}, trustWithGroup(false));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message.rfind("camera.calibration: " + bad + ": writable by others", 0), 0U)
      << s.error().message;
  ASSERT_EQ(::chmod(bad.c_str(), 0644), 0);
  EXPECT_TRUE(
      checkTrustedFiles({{"", good.path()}, {"camera.calibration", bad}}, trustWithGroup(false))
          .ok());
}

// The system's account database: nogroup is nobody's primary group, so it is nobody else's
// private group; a group no account exists for is never private.
TEST(FileTrust, GroupIsPrivateToUsesTheAccountDatabase) {
  EXPECT_FALSE(groupIsPrivateTo(65534, 0));                     // nogroup: nobody's, not root's
  EXPECT_FALSE(groupIsPrivateTo(4'000'000'000U, ::geteuid()));  // no such group
}

// The repository's own files as git checks them out here, with the files they name: what
// scripts/run.sh and the tests read, so the check must let them through.
TEST(FileTrust, TheShippedConfigurationsAreTrustedAsCheckedOut) {
  for (const char* name : {"auv-homing.yaml", "auv-homing-vehicle.yaml"}) {
    const auto c = loadServiceConfig(std::string(SSL_SOURCE_DIR) + "/config/" + name);
    ASSERT_TRUE(c.ok()) << c.error().message;
    const std::vector<InputFile> files = inputFiles(*c);
    EXPECT_GE(files.size(), 3U) << name;
    const Status s = checkTrustedFiles(files, processFileTrust());
    EXPECT_TRUE(s.ok()) << s.error().message;
  }
}

TEST(InputFiles, ListsEveryFileTheConfigurationWasReadFrom) {
  const auto c = loadServiceConfig(std::string(SSL_SOURCE_DIR) + "/config/auv-homing.yaml");
  ASSERT_TRUE(c.ok()) << c.error().message;
  const std::vector<InputFile> files = inputFiles(*c);
  ASSERT_GE(files.size(), 3U);
  EXPECT_EQ(files[0].field, "");
  EXPECT_EQ(files[0].path, c->path);
  bool vehicle = false;
  bool world = false;
  for (const InputFile& f : files) {
    vehicle = vehicle || (f.field == "sim.vehicle" && f.path == c->sim.vehicle_path);
    world = world || (f.field == "sim.world" && f.path == c->sim.world_path);
  }
  EXPECT_TRUE(vehicle);
  EXPECT_TRUE(world);
}

// ---- yaml::readFile ----------------------------------------------------------------------

TEST(ReadFile, ReadsARegularFile) {
  TempFile f("a.yaml", 0644, 5000);
  const Result<std::string> r = yaml::readFile(f.path());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(*r, std::string(5000, '#'));
}

TEST(ReadFile, RefusesADirectory) {
  TempFile f("a.yaml", 0644);
  const Result<std::string> r = yaml::readFile(f.dir().string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, f.dir().string() + ": not a regular file (a directory)");
}

// A FIFO would block the start-up (no writer) or never end; it is refused at once.
TEST(ReadFile, RefusesAFifoWithoutBlocking) {
  TempFile f("a.yaml", 0644);
  const std::string fifo = (f.dir() / "fifo.yaml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const Result<std::string> r = yaml::readFile(fifo);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, fifo + ": not a regular file (a FIFO)");
}

TEST(ReadFile, RefusesACharacterDevice) {
  const Result<std::string> r = yaml::readFile("/dev/zero");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "/dev/zero: not a regular file (a character device)");
}

TEST(ReadFile, RefusesAFileOverTheLimit) {
  TempFile f("big.yaml", 0644, yaml::kMaxConfigFileBytes + 1);
  const Result<std::string> r = yaml::readFile(f.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message,
            f.path() +
                ": larger than 1048576 bytes: not a configuration file (or give a smaller "
                "one)");
  // At the limit exactly, it is read.
  TempFile g("limit.yaml", 0644, yaml::kMaxConfigFileBytes);
  const Result<std::string> ok = yaml::readFile(g.path());
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_EQ(ok->size(), yaml::kMaxConfigFileBytes);
}

TEST(ReadFile, TheLoadersRefuseThroughIt) {
  TempFile f("a.yaml", 0644);
  const auto r = loadServiceConfig(f.dir().string());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, f.dir().string() + ": not a regular file (a directory)");
}

TEST(ReadFile, AMissingFileIsNamed) {
  const Result<std::string> r = yaml::readFile("/nonexistent/a.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().message, "/nonexistent/a.yaml: cannot open");
}

}  // namespace
}  // namespace ssl::config
