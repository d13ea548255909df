// hal/ is pure: every #include <...> under hal/ is a C++ standard header (no OS, POSIX or
// Linux headers), and every #include "..." is hal's own, base's, or core/rt's (the lock-free
// handoffs: the cameras' FramePool hands buffers between threads with them).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "include_scan.hpp"

namespace {

// The C++20 standard library headers hal/ may use (C headers only in their <cxxx> form).
const std::set<std::string> kStandard = {
    "algorithm",        "array",       "atomic",       "bit",
    "cassert",          "cerrno",      "chrono",       "cmath",
    "compare",          "concepts",    "cstddef",      "cstdint",
    "cstdio",           "cstdlib",     "cstring",      "functional",
    "initializer_list", "iosfwd",      "istream",      "iterator",
    "limits",           "memory",      "new",          "numeric",
    "optional",         "ostream",     "span",         "sstream",
    "string",           "string_view", "system_error", "tuple",
    "type_traits",      "utility",     "variant",      "vector"};

TEST(HalPurity, OnlyStandardAndProjectHeaders) {
  const ssl::testing::IncludeScan scan =
      ssl::testing::scanIncludes(std::filesystem::path(SSL_SOURCE_DIR) / "hal");
  for (const auto& inc : scan.includes) {
    if (inc.angle) {
      EXPECT_TRUE(kStandard.count(inc.name))
          << inc.where << ": <" << inc.name << "> is not allowed in hal/";
    } else {
      EXPECT_TRUE(inc.name.rfind("hal/", 0) == 0 || inc.name.rfind("base/", 0) == 0 ||
                  inc.name.rfind("rt/", 0) == 0)
          << inc.where << ": \"" << inc.name << "\" is not a hal/, base/ or rt/ header";
    }
  }
  EXPECT_GT(scan.files, 40);  // the scan found the sources
}

}  // namespace
