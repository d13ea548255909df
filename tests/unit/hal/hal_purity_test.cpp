// hal/ is pure: every #include <...> under hal/ is a C++ standard header (no OS, POSIX or
// Linux headers), and every #include "..." is one of the project's own.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <string>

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
  const std::filesystem::path root = std::filesystem::path(SSL_SOURCE_DIR) / "hal";
  const std::regex include_re(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp") continue;
    ++files;
    std::ifstream in(entry.path());
    std::string line;
    int n = 0;
    while (std::getline(in, line)) {
      ++n;
      std::smatch m;
      if (!std::regex_search(line, m, include_re)) continue;
      const std::string where = entry.path().string() + ":" + std::to_string(n);
      if (m[1] == "<") {
        EXPECT_TRUE(kStandard.count(m[2])) << where << ": <" << m[2] << "> is not allowed in hal/";
      } else {
        const std::string h = m[2];
        EXPECT_TRUE(h.rfind("hal/", 0) == 0 || h.rfind("base/", 0) == 0)
            << where << ": \"" << h << "\" is not a hal/ or base/ header";
      }
    }
  }
  EXPECT_GT(files, 40);  // the scan found the sources
}

}  // namespace
