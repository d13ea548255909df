// core/ is pure: every #include <...> under core/ is a C++ standard header that does no I/O,
// reads no clock and starts no thread, or Eigen's; every #include "..." is another core
// header; and core's CMake targets link nothing but core targets and Eigen. What the design
// card promises ("pure libraries, no OS calls") and what makes core testable without hardware.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include "include_scan.hpp"

namespace {

namespace fs = std::filesystem;

// The C++20 library headers core/ may use: containers, algorithms, numerics, atomics (the
// lock-free handoffs of core/rt), string formatting in memory. Not <thread>, <mutex>,
// <chrono>, <fstream>, <iostream>, <filesystem>, <ctime>, <csignal>: the callers own threads,
// clocks and files, and pass time in.
const std::set<std::string> kStandard = {
    "algorithm",        "array",    "atomic",  "bit",     "cassert", "cmath",       "compare",
    "concepts",         "cstddef",  "cstdint", "cstdio",  "cstdlib", "cstring",     "functional",
    "initializer_list", "iterator", "limits",  "memory",  "new",     "numbers",     "numeric",
    "optional",         "random",   "span",    "sstream", "string",  "string_view", "tuple",
    "type_traits",      "utility",  "variant", "vector"};

// The core folders, i.e. the prefixes a "..." include may start with.
std::set<std::string> coreFolders() {
  std::set<std::string> folders;
  for (const auto& entry : fs::directory_iterator(fs::path(SSL_SOURCE_DIR) / "core")) {
    if (entry.is_directory()) folders.insert(entry.path().filename().string() + "/");
  }
  return folders;
}

TEST(CorePurity, OnlyStandardEigenAndCoreHeaders) {
  const std::set<std::string> folders = coreFolders();
  ASSERT_GE(folders.size(), 6U);  // base, control, geometry, render, rt, ssl, tracking
  const ssl::testing::IncludeScan scan =
      ssl::testing::scanIncludes(fs::path(SSL_SOURCE_DIR) / "core");
  for (const auto& inc : scan.includes) {
    if (inc.angle) {
      EXPECT_TRUE(kStandard.count(inc.name) != 0 || inc.name.rfind("Eigen/", 0) == 0)
          << inc.where << ": <" << inc.name << "> is not allowed in core/";
    } else {
      const std::string folder = inc.name.substr(0, inc.name.find('/') + 1);
      // A bare "x.hpp" is a sibling in the same core folder.
      EXPECT_TRUE(inc.name.find('/') == std::string::npos || folders.count(folder) != 0)
          << inc.where << ": \"" << inc.name << "\" is not a core/ header";
    }
  }
  EXPECT_GT(scan.files, 60);  // the scan found the sources
}

// The words of every target_link_libraries(...) call in core/*/CMakeLists.txt.
TEST(CorePurity, TargetsLinkOnlyCoreAndEigen) {
  int calls = 0;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(SSL_SOURCE_DIR) / "core")) {
    if (entry.path().filename() != "CMakeLists.txt") continue;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    for (std::size_t at = s.find("target_link_libraries("); at != std::string::npos;
         at = s.find("target_link_libraries(", at + 1)) {
      ++calls;
      const std::size_t end = s.find(')', at);
      std::istringstream words(s.substr(at + 22, end - at - 22));
      std::string w;
      words >> w;  // the target being linked
      while (words >> w) {
        if (w == "PUBLIC" || w == "PRIVATE" || w == "INTERFACE") continue;
        // ssl::warnings is the compile-flags interface target; every other ssl:: target
        // named here must be one of core's own (its folder has the same name).
        const bool ok = w == "Eigen3::Eigen" || w == "ssl::warnings" ||
                        (w.rfind("ssl::", 0) == 0 &&
                         fs::exists(fs::path(SSL_SOURCE_DIR) / "core" / w.substr(5)));
        EXPECT_TRUE(ok) << entry.path().string() << ": links " << w;
      }
    }
  }
  EXPECT_GT(calls, 5);
}

}  // namespace
