# tests/kernel: the drivers against real Linux drivers (vcan, vivid, gpio-sim) in a VM.
#
# Each test binary is one ctest test, label `kernel`, that boots the VM once
# (scripts/vm/run-in-vm.sh) and runs the binary there. Without qemu or the Debian kernel the
# test is reported as skipped (exit 77), never passed; SSL_VM_REQUIRED=1 (CI) makes it fail.
# The binaries refuse to run outside the VM (kernel_test_main.cpp).
#
# The guest is the architecture the tests are built for: amd64 (qemu-system-x86_64) for the
# native build, arm64 (qemu-system-aarch64 -M virt, Debian's arm64 kernel) for the aarch64
# cross build (preset aarch64, test preset kernel-aarch64): qemu-user, the cross presets'
# emulator, does not translate the V4L2 and GPIO ioctls. Other targets (armhf) have no guest:
# their kernel tests report skipped (or fail with SSL_VM_REQUIRED=1).
set(SSL_VM_DIR ${PROJECT_SOURCE_DIR}/scripts/vm)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  set(SSL_VM_ARCH amd64)
elseif(CMAKE_SYSTEM_PROCESSOR MATCHES "^(aarch64|arm64)$")
  set(SSL_VM_ARCH arm64)
else()
  set(SSL_VM_ARCH ${CMAKE_SYSTEM_PROCESSOR})
endif()

# The one-time set-up (kernel download, gpio-sim build, initramfs) as its own test, so its
# time is not charged to the first driver test; it is a no-op when the cache is ready.
add_test(NAME kernel.vm_setup COMMAND ${SSL_VM_DIR}/setup.sh --arch ${SSL_VM_ARCH})
set_tests_properties(kernel.vm_setup PROPERTIES
  LABELS kernel FIXTURES_SETUP ssl_vm SKIP_RETURN_CODE 77 TIMEOUT 900)

# ssl_tests_kernel builds them all (scripts/ci-cross.sh), like ssl_tests_<label> elsewhere.
add_custom_target(ssl_tests_kernel)

add_library(ssl_kernel_test_main STATIC kernel_test_main.cpp)
target_link_libraries(ssl_kernel_test_main PUBLIC GTest::gtest PRIVATE ssl::warnings)

# ssl_add_kernel_test(NAME SOURCES a.cpp LIBS ssl::x [VM_TIMEOUT S]): a GoogleTest binary run
# in the VM, which is stopped after VM_TIMEOUT seconds (default 300, run-in-vm.sh's).
function(ssl_add_kernel_test name)
  cmake_parse_arguments(T "" "VM_TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_VM_TIMEOUT)
    set(T_VM_TIMEOUT 300)
  endif()
  add_executable(${name} ${T_SOURCES})
  add_dependencies(ssl_tests_kernel ${name})
  target_link_libraries(${name} PRIVATE ${T_LIBS} ssl_kernel_test_main ssl_test_support ssl::warnings)
  target_compile_definitions(${name} PRIVATE SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME kernel.${name}
    COMMAND ${SSL_VM_DIR}/run-in-vm.sh --arch ${SSL_VM_ARCH} --share ${PROJECT_BINARY_DIR}
      --timeout ${T_VM_TIMEOUT} --
      $<TARGET_FILE:${name}> --gtest_output=xml:${CMAKE_CURRENT_BINARY_DIR}/${name}.xml)
  set_tests_properties(kernel.${name} PROPERTIES
    LABELS kernel SKIP_RETURN_CODE 77 FIXTURES_REQUIRED ssl_vm TIMEOUT 600)
endfunction()

ssl_add_kernel_test(ssl_socketcan_kernel_test
  SOURCES socketcan_kernel_test.cpp
  LIBS ssl::socketcan)

ssl_add_kernel_test(ssl_gpiod_kernel_test
  SOURCES gpiod_kernel_test.cpp
  LIBS ssl::gpiod)

ssl_add_kernel_test(ssl_v4l2_kernel_test
  SOURCES v4l2_kernel_test.cpp
  LIBS ssl::v4l2)

ssl_add_kernel_test(ssl_dronecan_vcan_kernel_test
  SOURCES dronecan_vcan_kernel_test.cpp
  LIBS ssl::socketcan ssl::vehicle)

# Replaces global operator new: its own executable.
ssl_add_kernel_test(ssl_driver_alloc_kernel_test
  SOURCES driver_alloc_kernel_test.cpp
  LIBS ssl::v4l2 ssl::socketcan ssl::gpiod)

pkg_check_modules(TURBOJPEG_KTEST REQUIRED IMPORTED_TARGET libturbojpeg)
ssl_add_kernel_test(ssl_v4l2_loopback_kernel_test
  SOURCES v4l2_loopback_kernel_test.cpp
  LIBS ssl::v4l2 PkgConfig::TURBOJPEG_KTEST)

# The production binary in the loop (issue 18): auv-homing (hal: linux) against sim-bridge on
# v4l2loopback, vcan0 and gpio-sim. amd64 guest only: under the arm64 guest's TCG the world
# and the service cannot keep real time (docs/measurements.md, "The production binary in the
# loop"). Two emulated CPUs (the bridge and the service run side by side), and a longer
# timeout: its seven runs take about 4 min of simulated (= wall) time; alone (RUN_SERIAL), as
# another guest beside it would take the CPU the world needs to keep real time.
if(SSL_VM_ARCH STREQUAL "amd64")
  ssl_add_kernel_test(ssl_closed_loop_kernel_test
    SOURCES closed_loop_kernel_test.cpp
    LIBS ssl::base
    VM_TIMEOUT 800)
  add_dependencies(ssl_closed_loop_kernel_test sim-bridge auv-homing)
  set(SSL_CLOSED_LOOP_RECORD ${CMAKE_CURRENT_BINARY_DIR}/closed_loop_record)
  target_compile_definitions(ssl_closed_loop_kernel_test PRIVATE
    SSL_SIM_BRIDGE="$<TARGET_FILE:sim-bridge>" SSL_AUV_HOMING="$<TARGET_FILE:auv-homing>"
    SSL_CLOSED_LOOP_RECORD_DIR="${SSL_CLOSED_LOOP_RECORD}")
  set_tests_properties(kernel.ssl_closed_loop_kernel_test PROPERTIES
    TIMEOUT 900 ENVIRONMENT "SSL_VM_SMP=2" RUN_SERIAL TRUE
    FIXTURES_SETUP ssl_closed_loop_record)
  # The record/replay round trip: the stand-off run's recording, replayed on the host.
  add_test(NAME kernel.closed_loop_replay
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/closed_loop/replay_check.sh $<TARGET_FILE:auv-homing>
      ${SSL_CLOSED_LOOP_RECORD})
  set_tests_properties(kernel.closed_loop_replay PROPERTIES
    LABELS kernel SKIP_RETURN_CODE 77 FIXTURES_REQUIRED ssl_closed_loop_record TIMEOUT 300)
endif()
