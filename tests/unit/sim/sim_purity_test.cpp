// sim/ is pure: the world (sim/include, sim/src) includes only C++ standard headers without
// clocks, threads or I/O, Eigen, and core's headers; the HAL adapters (sim/hal) also hal/'s, and
// atomics, but no OS headers; and sim/ has no other sources. Reading the simulator's files and
// the wall clock live in the application (app/sim_io); sim/CMakeLists.txt checks the link edges.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "include_scan.hpp"

namespace {

const std::set<std::string> kPureStandard = {
    "algorithm",        "array",  "cassert", "cmath",    "cstddef", "cstdint",
    "cstring",          "limits", "numbers", "optional", "span",    "sstream",
    "initializer_list", "string", "utility", "vector",   "memory",  "variant"};

struct Rule {
  std::string folder;                 // under sim/
  std::set<std::string> extra_std;    // standard headers allowed on top of kPureStandard
  std::vector<std::string> projects;  // allowed "..." prefixes
};

int scan(const Rule& rule) {
  const ssl::testing::IncludeScan scan =
      ssl::testing::scanIncludes(std::filesystem::path(SSL_SOURCE_DIR) / "sim" / rule.folder);
  for (const auto& inc : scan.includes) {
    if (inc.angle) {
      const bool ok = kPureStandard.count(inc.name) != 0 || rule.extra_std.count(inc.name) != 0 ||
                      inc.name.rfind("Eigen/", 0) == 0;
      EXPECT_TRUE(ok) << inc.where << ": <" << inc.name << "> is not allowed in sim/"
                      << rule.folder;
    } else {
      bool ok = false;
      for (const std::string& p : rule.projects) ok = ok || inc.name.rfind(p, 0) == 0;
      EXPECT_TRUE(ok) << inc.where << ": \"" << inc.name << "\" is not allowed in sim/"
                      << rule.folder;
    }
  }
  return scan.files;
}

TEST(SimPurity, TheWorldHasNoClockThreadsOrIo) {
  // geometry/: the camera model, for the simulated lens's distortion (pure core, like render).
  const std::vector<std::string> core{"sim/", "base/", "render/", "target/", "geometry/"};
  const int files = scan({"include", {}, core}) + scan({"src", {}, core});
  EXPECT_GT(files, 15);  // the scan found the sources
}

TEST(SimPurity, TheHalAdaptersHaveNoOsHeaders) {
  EXPECT_GT(scan({"hal", {"atomic", "functional"}, {"sim/", "base/", "hal/", "rt/"}}),
            7);  // the scan found the sources
}

// Every source under sim/ is in a folder the tests above scan: a new folder (as sim/io, with
// the file loaders and the clock, once was) would escape them.
TEST(SimPurity, EverySourceIsScanned) {
  const std::filesystem::path root = std::filesystem::path(SSL_SOURCE_DIR) / "sim";
  const std::set<std::string> scanned = {"include", "src", "hal"};
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp" && ext != ".h" && ext != ".cc") continue;
    const std::string top = entry.path().lexically_relative(root).begin()->string();
    EXPECT_EQ(scanned.count(top), 1U) << entry.path().string() << " is outside sim/include, "
                                      << "sim/src and sim/hal: the purity rules do not see it";
  }
}

}  // namespace
