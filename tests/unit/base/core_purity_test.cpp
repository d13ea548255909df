// core/ is pure: every #include <...> under core/ is a C++ standard header without threads,
// clocks or files, or Eigen's; every #include "..." is one of core's own (no hal/, no OS).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace {

// The C++20 standard library (C headers only in their <cxxx> form), less what reads a clock,
// starts or synchronises threads, or touches files and streams: core takes time as an
// argument, does no I/O and starts no threads (atomics are allowed: core/rt's handoffs).
const std::set<std::string> kStandard = {"algorithm",
                                         "any",
                                         "array",
                                         "atomic",
                                         "bit",
                                         "bitset",
                                         "cassert",
                                         "cctype",
                                         "cerrno",
                                         "cfloat",
                                         "charconv",
                                         "cinttypes",
                                         "climits",
                                         "cmath",
                                         "compare",
                                         "complex",
                                         "concepts",
                                         "cstddef",
                                         "cstdint",
                                         "cstdio",
                                         "cstdlib",
                                         "cstring",
                                         "deque",
                                         "exception",
                                         "expected",
                                         "functional",
                                         "initializer_list",
                                         "iterator",
                                         "limits",
                                         "memory",
                                         "new",
                                         "numbers",
                                         "numeric",
                                         "optional",
                                         "random",
                                         "ranges",
                                         "ratio",
                                         "source_location",
                                         "span",
                                         "sstream",
                                         "stdexcept",
                                         "string",
                                         "string_view",
                                         "system_error",
                                         "tuple",
                                         "type_traits",
                                         "typeinfo",
                                         "utility",
                                         "variant",
                                         "vector"};

const std::set<std::string> kCoreModules = {"base", "control", "geometry", "render",
                                            "rt",   "ssl",     "tracking"};

TEST(CorePurity, OnlyStandardEigenAndCoreHeaders) {
  const std::filesystem::path root = std::filesystem::path(SSL_SOURCE_DIR) / "core";
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".hpp" && ext != ".cpp" && ext != ".inc") continue;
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
      const std::string name = line.substr(open + 1, close - open - 1);
      const std::string where = entry.path().string() + ":" + std::to_string(n);
      if (line[open] == '<') {
        EXPECT_TRUE(kStandard.count(name) || name.rfind("Eigen/", 0) == 0)
            << where << ": <" << name << "> is not allowed in core/";
      } else {
        const std::size_t slash = name.find('/');
        EXPECT_TRUE(slash != std::string::npos && kCoreModules.count(name.substr(0, slash)))
            << where << ": \"" << name << "\" is not a core/ header";
      }
    }
  }
  EXPECT_GT(files, 80);  // the scan found the sources
}

}  // namespace
