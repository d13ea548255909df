# Cross toolchain for a 32-bit ARM computer running Debian armhf (e.g. a Raspberry Pi 2/3 or
# i.MX 6 with a 32-bit system): Debian's g++-arm-linux-gnueabihf, the target's libraries as
# :armhf multiarch packages, tests under qemu-arm. Preset: armhf.
#
# Debian's armhf baseline is ARMv7-A with VFPv3-D16 and no NEON, so the detector's portable
# kernels compile to scalar code here. A board known to have NEON (every Cortex-A7/A9/A53/A72
# of interest) can add -mfpu=neon-vfpv4 to CMAKE_CXX_FLAGS; the binary then traps on a CPU
# without NEON, which is why it is not the default.
set(CMAKE_SYSTEM_PROCESSOR armv7l)
set(SSL_CROSS_TRIPLET arm-linux-gnueabihf)
set(SSL_CROSS_DEB_ARCH armhf)
set(SSL_CROSS_QEMU qemu-arm)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
