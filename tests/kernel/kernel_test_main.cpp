// main() of the kernel tests: refuses to run anywhere but inside the kernel-test VM.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  // /init of the VM sets SSL_IN_VM=1 (scripts/vm/init.sh). On the host these tests would
  // find no vcan0, /dev/video0 or gpio-sim and prove nothing, so they fail rather than skip.
  const char* in_vm = std::getenv("SSL_IN_VM");
  if (in_vm == nullptr || std::strcmp(in_vm, "1") != 0) {
    std::fprintf(stderr,
                 "%s: kernel test outside the test VM (SSL_IN_VM is not 1): run it with\n"
                 "  scripts/vm/run-in-vm.sh %s   or   ctest -L kernel\n",
                 argv[0], argv[0]);
    return 1;
  }
  return RUN_ALL_TESTS();
}
