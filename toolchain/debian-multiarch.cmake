# Shared part of the Debian cross toolchain files: compilers, multiarch search paths, emulator.
#
# Included by aarch64-linux-gnu.cmake and arm-linux-gnueabihf.cmake with SSL_CROSS_TRIPLET
# (the GNU triplet, which is also Debian's multiarch folder name), SSL_CROSS_DEB_ARCH (the
# Debian architecture) and SSL_CROSS_QEMU (the qemu-user binary) set.
#
# Why no sysroot: Debian's cross compilers (g++-<triplet>) already search the multiarch
# folders /usr/include/<triplet> and /usr/lib/<triplet>, which is where the target's
# libraries land with `apt-get install libfoo-dev:<arch>`; architecture-independent headers
# (Eigen, yaml-cpp) are shared with the build machine's packages in /usr/include. So the
# "sysroot" is / and CMake only needs to know the multiarch folder name.
set(CMAKE_SYSTEM_NAME Linux)

set(CMAKE_C_COMPILER ${SSL_CROSS_TRIPLET}-gcc)
set(CMAKE_CXX_COMPILER ${SSL_CROSS_TRIPLET}-g++)

# find_library / find_package look in lib/<triplet> (never the build machine's
# lib/x86_64-linux-gnu); programs (pkg-config, python3, systemd-analyze) are the build machine's.
set(CMAKE_LIBRARY_ARCHITECTURE ${SSL_CROSS_TRIPLET})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)

# pkg-config: only the target's .pc files (Debian ships no <triplet>-pkg-config wrapper for
# a foreign architecture unless pkgconf is set up for it; the environment does the same).
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/${SSL_CROSS_TRIPLET}/pkgconfig:/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "")

# yaml-cpp: bookworm's libyaml-cpp-dev is not Multi-Arch: same, so libyaml-cpp-dev:<arch>
# cannot be installed next to the build machine's libyaml-cpp-dev (the native build needs
# it). The target's runtime library (libyaml-cpp0.7:<arch>) can; yaml-cpp-multiarch/ makes
# the imported target from it and the shared headers. A root where the target's
# libyaml-cpp-dev is installed uses that package's own configuration instead.
if(NOT EXISTS "/usr/lib/${SSL_CROSS_TRIPLET}/cmake/yaml-cpp/yaml-cpp-config.cmake")
  set(yaml-cpp_DIR "${CMAKE_CURRENT_LIST_DIR}/yaml-cpp-multiarch" CACHE PATH
    "yaml-cpp for the target: runtime library from multiarch, headers shared")
endif()

# ctest, gtest_discover_tests and add_custom_command run the target's programs through
# qemu-user. No -L: libc6:<arch> (pulled in by the -dev packages) puts the dynamic loader
# where the binaries look for it, and the loader finds the multiarch libraries.
find_program(SSL_CROSS_EMULATOR ${SSL_CROSS_QEMU})
if(SSL_CROSS_EMULATOR)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${SSL_CROSS_EMULATOR})
endif()

# CPack's Debian architecture (packaging/CMakeLists.txt reads it).
set(SSL_DEB_ARCHITECTURE ${SSL_CROSS_DEB_ARCH} CACHE STRING "Debian architecture of the .deb")
