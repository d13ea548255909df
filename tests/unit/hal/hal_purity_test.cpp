// hal/ is pure: every #include <...> under hal/ is a C++ standard header (no OS, POSIX or
// Linux headers), and every #include "..." is one of the project's own.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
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
      // "#include <x>" or "#include \"x\"" (std::regex trips a GCC 12 warning under ASan).
      const std::size_t hash = line.find_first_not_of(" \t");
      if (hash == std::string::npos || line.compare(hash, 8, "#include") != 0) continue;
      const std::size_t open = line.find_first_of("<\"", hash + 8);
      if (open == std::string::npos) continue;
      const std::size_t close = line.find(line[open] == '<' ? '>' : '"', open + 1);
      if (close == std::string::npos) continue;
      const bool angle = line[open] == '<';
      const std::string name = line.substr(open + 1, close - open - 1);
      const std::string where = entry.path().string() + ":" + std::to_string(n);
      if (angle) {
        EXPECT_TRUE(kStandard.count(name)) << where << ": <" << name << "> is not allowed in hal/";
      } else {
        EXPECT_TRUE(name.rfind("hal/", 0) == 0 || name.rfind("base/", 0) == 0)
            << where << ": \"" << name << "\" is not a hal/ or base/ header";
      }
    }
  }
  EXPECT_GT(files, 40);  // the scan found the sources
}

}  // namespace
