# ssl-homing: vision-based target identification and homing for an AUV.
cmake_minimum_required(VERSION 3.24)
project(ssl-homing VERSION 0.1.0 DESCRIPTION "Self-similar landmark homing for AUVs" LANGUAGES CXX)

option(SSL_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(SSL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SSL_BUILD_BENCH "Build the Google Benchmark suite (ssl-bench)" ON)
option(SSL_BUILD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; preset fuzz)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# Warnings live on an interface target that our own targets link, never in global flags,
# so third-party headers and consumers are not affected.
add_library(ssl_warnings INTERFACE)
add_library(ssl::warnings ALIAS ssl_warnings)
target_compile_options(ssl_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
  -Wnull-dereference -Wdouble-promotion -Wformat=2 -Wimplicit-fallthrough
  $<$<BOOL:${SSL_WERROR}>:-Werror>)
# GCC's -Wdouble-promotion flags float operands promoted in arithmetic (the accident it is
# meant to catch, kept by the GCC builds); clang's also flags every deliberate widening
# initialisation (`const double c = cos_[i]`, `double{f}`), which the code uses to compute in
# double on float data. The clang builds (the fuzz preset) keep GCC's meaning by not using it.
target_compile_options(ssl_warnings INTERFACE $<$<CXX_COMPILER_ID:Clang>:-Wno-double-promotion>)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
find_package(PNG REQUIRED)
find_package(yaml-cpp REQUIRED)
include(GNUInstallDirs)

add_subdirectory(core)
add_subdirectory(hal)
add_subdirectory(drivers)
add_subdirectory(sim)
add_subdirectory(app)
add_subdirectory(systemd)
add_subdirectory(packaging)

if(SSL_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SSL_BUILD_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  add_subdirectory(tests/fuzz)
endif()

if(SSL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
