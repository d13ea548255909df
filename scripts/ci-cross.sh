#!/usr/bin/env bash
# CI's cross-compiled part (.ci/run calls it last): the aarch64 preset (Release at -O2,
# Debian's g++-aarch64-linux-gnu, arm64 multiarch libraries) builds the programs, the unit
# tests and the arm64 .deb; ctest runs them under qemu-aarch64, including the detector's
# kernel equivalence tests (NEON against the scalar reference) and the package test (dpkg -x,
# then auv-homing --version and the unit's --check-config line under qemu-user).
# The amd64 .deb is built and tested by scripts/test.sh (label package of the default preset).
# Then the driver tests (label kernel) built for aarch64 on an arm64 guest: qemu-system-aarch64
# -M virt with Debian's arm64 kernel (scripts/vm/, run-in-vm.sh --arch arm64; qemu-user does
# not translate the V4L2 and GPIO ioctls), required to run (SSL_VM_REQUIRED=1: a skip fails).
#
# Bounded for CI's budget: the presets build only the programs and the unit and driver tests
# (no quality, ablation or benchmark builds).
# Left out, measured too slow under qemu for CI: the integration tests (the service
# closed-loop on the simulator: more than 8 minutes for one of them under qemu-aarch64). Run
# them by hand: cmake --build --preset aarch64 --target ssl_tests_integration &&
# ctest --preset aarch64 -L integration
set -euo pipefail
cd "$(dirname "$0")/.."

start_s=$(date +%s)
scripts/install-deps.sh            # Eigen and yaml-cpp headers, dpkg-dev (no-op after test.sh)
scripts/install-cross-deps.sh arm64
cmake --preset aarch64
cmake --build --preset aarch64 -j2  # the preset's targets: programs, unit and driver tests
ctest --preset aarch64 -L 'unit|package'
echo "ci-cross: aarch64 build and tests under qemu in $(($(date +%s) - start_s)) s"

kernel_start_s=$(date +%s)
SSL_VM_REQUIRED=1 ctest --preset kernel-aarch64
echo "ci-cross: aarch64 driver tests on the arm64 guest in $(($(date +%s) - kernel_start_s)) s"

# armhf (32-bit ARM): the programs. What it catches that arm64 does not: 32-bit size_t, long,
# streamsize and time_t, and alignment (-Wcast-align): it found two such errors that had kept
# the preset from building. The unit tests build and pass under qemu-arm too (638/638 in
# 400 s on 2 cores: cmake --build --preset armhf --target ssl_tests_unit && ctest --preset
# armhf -L unit), but are left out here for CI's time budget.
armhf_start_s=$(date +%s)
scripts/install-cross-deps.sh armhf
cmake --preset armhf
cmake --build --preset armhf -j2  # the preset's targets: the programs
echo "ci-cross: armhf build in $(($(date +%s) - armhf_start_s)) s"
