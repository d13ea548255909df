// Test helper: runs one of the project's command-line tools and captures its output.
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace ssl::testing {

// The whole file as bytes ("" if it cannot be read).
inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A path in the test temporary directory, unique to the running test.
inline std::string tempPath(const std::string& prefix, const std::string& suffix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  return (std::filesystem::path(::testing::TempDir()) / (prefix + info->name() + suffix)).string();
}

struct ToolRun {
  int status;  // exit status, -1 if the tool did not exit normally
  std::string out, err;
};

// Runs `exe args` through the shell (args are shell words: quote them), capturing stdout and
// stderr in files named after the running test. In a cross build the tool goes through the
// build's emulator (SSL_TOOL_EMULATOR: qemu-user, CMAKE_CROSSCOMPILING_EMULATOR): a test
// that itself runs under qemu-user cannot exec a foreign binary where binfmt_misc is absent.
inline ToolRun runTool(const std::string& exe, const std::string& prefix, const std::string& args) {
  const std::string out = tempPath(prefix, ".stdout");
  const std::string err = tempPath(prefix, ".stderr");
#ifdef SSL_TOOL_EMULATOR
  const std::string emulator = std::string("'") + SSL_TOOL_EMULATOR + "' ";
#else
  const std::string emulator;
#endif
  const std::string cmd = emulator + "'" + exe + "' " + args + " >'" + out + "' 2>'" + err + "'";
  const int raw = std::system(cmd.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, readText(out), readText(err)};
}

}  // namespace ssl::testing
