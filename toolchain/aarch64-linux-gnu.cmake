# Cross toolchain for the vehicle's 64-bit ARM computer (Raspberry Pi 4/5, Jetson, i.MX 8):
# Debian's g++-aarch64-linux-gnu, the target's libraries as :arm64 multiarch packages, tests
# under qemu-aarch64 (scripts/ci-cross.sh installs all of it). Preset: aarch64.
# NEON is part of the AArch64 baseline: the detector's portable kernels use it as they are.
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(SSL_CROSS_TRIPLET aarch64-linux-gnu)
set(SSL_CROSS_DEB_ARCH arm64)
set(SSL_CROSS_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/debian-multiarch.cmake)
