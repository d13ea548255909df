// vmEnv(): the facts /init of the kernel-test VM exports (device names, sysfs paths).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace ssl::kernel_test {

// The value of an SSL_VM_* variable; an empty string (and a test failure) if it is unset.
inline std::string vmEnv(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') {
    ADD_FAILURE() << name << " is not set: is this the kernel-test VM (scripts/vm/init.sh)?";
    return {};
  }
  return v;
}

// Runs a shell command in the VM (tc, cansend, rmmod...); returns its exit status.
inline int shell(const std::string& command) {
  const int r = std::system(command.c_str());
  return r == -1 ? -1 : WEXITSTATUS(r);
}

// Writes `text` to a sysfs attribute; false (and a test failure) if it cannot.
inline bool writeSysfs(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    ADD_FAILURE() << "cannot open " << path;
    return false;
  }
  const bool ok = std::fputs(text.c_str(), f) >= 0;
  return std::fclose(f) == 0 && ok;
}

// The first line of a sysfs attribute, without the newline.
inline std::string readSysfs(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "r");
  if (f == nullptr) {
    ADD_FAILURE() << "cannot open " << path;
    return {};
  }
  char buf[256] = {};
  const bool ok = std::fgets(buf, sizeof buf, f) != nullptr;
  std::fclose(f);
  std::string s = ok ? buf : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
  return s;
}

}  // namespace ssl::kernel_test
