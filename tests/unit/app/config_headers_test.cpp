// The loaders' public headers do not expose yaml-cpp: only ssl::yaml and the loaders' internal
// readers (*_reader.hpp, service/section_readers.hpp) include it, so a consumer of ssl::config or
// ssl::service_config never compiles against it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

bool internal(const fs::path& p) {
  const std::string name = p.filename().string();
  return name == "section_readers.hpp" ||
         (name.size() > 11 && name.compare(name.size() - 11, 11, "_reader.hpp") == 0);
}

TEST(ConfigHeaders, PublicHeadersDoNotIncludeYaml) {
  int headers = 0;
  for (const char* folder : {"app/config", "app/sim_io"}) {
    for (const auto& entry : fs::recursive_directory_iterator(fs::path(SSL_SOURCE_DIR) / folder)) {
      if (entry.path().extension() != ".hpp" || internal(entry.path())) continue;
      ++headers;
      std::ifstream in(entry.path());
      std::string line;
      int n = 0;
      while (std::getline(in, line)) {
        ++n;
        if (line.rfind("#include", 0) != 0) continue;
        EXPECT_EQ(line.find("yaml-cpp/"), std::string::npos) << entry.path() << ":" << n;
        EXPECT_EQ(line.find("\"yaml/"), std::string::npos) << entry.path() << ":" << n;
      }
    }
  }
  EXPECT_GT(headers, 15);  // the scan found the headers
}

}  // namespace
