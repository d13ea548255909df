#!/usr/bin/env bash
# Installs the Debian packages the build, the tests and their test images need (idempotent).
set -euo pipefail

# Build and test toolchain, then the photographs the quality tests use as backgrounds:
# scikit-image's sample images, GNOME's wallpapers and dwebp to decode the .webp ones.
# Drivers: libgpiod 1.6 and libjpeg-turbo (MJPEG). Kernel-test VM (scripts/vm/): qemu, a
# static busybox for the initramfs, cpio and kmod to build it, xz and make for the
# out-of-tree gpio-sim, iproute2 (tc: a full CAN queue for the ENOBUFS test). The
# Debian kernel, its headers and source are downloaded by scripts/vm/setup.sh, not installed.
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libpng-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format clang-tidy
  # The fuzz preset (scripts/ci-fuzz.sh): clang 14 and its compiler-rt, which holds libFuzzer
  # and the ASan/UBSan runtimes clang links.
  clang libclang-rt-14-dev
  python3-skimage gnome-backgrounds webp
  libgpiod-dev libturbojpeg0-dev
  # can-utils: the hal tests check our candump logs against log2asc/asc2log, and the kernel
  # tests use cansend/candump inside the VM as a real CAN peer.
  can-utils
  qemu-system-x86 busybox-static cpio kmod xz-utils make iproute2
  # The homing service: sd_notify (libsystemd), systemd-analyze for the unit's tests, and
  # matplotlib for scripts/plot-telemetry.py (run by a test: it must be there).
  libsystemd-dev systemd python3-matplotlib
  # The package test (tests/package): dpkg-shlibdeps for the .deb's dependencies, and
  # qemu-user to run the unpacked package with its folder as root (qemu -L).
  dpkg-dev qemu-user
)

missing=()
native=$(dpkg --print-architecture)
for p in "${packages[@]}"; do
  # The build machine's instance (or the architecture-independent one) must be installed:
  # with a foreign architecture added (install-cross-deps.sh) a name can have two instances,
  # and dpkg -s refuses an ambiguous name; dpkg -s also succeeds for removed-but-configured
  # packages, hence the status check.
  if ! dpkg-query -W -f='${Architecture} ${Status}\n' "$p" 2>/dev/null |
       grep -Eq "^($native|all) install ok installed$"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

as_root=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
  else
    echo "install-deps: not root and no sudo; install these packages: ${missing[*]}" >&2
    exit 1
  fi
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
  "${missing[@]}"
