#!/usr/bin/env bash
# Installs what the cross builds need (idempotent): Debian's cross compiler and qemu-user on the
# build machine, and the target's libraries as multiarch packages (dpkg --add-architecture).
# usage: scripts/install-cross-deps.sh [arm64|armhf]...   (default: arm64)
#
# The target's libraries must be the same Debian version as the build machine's (Multi-Arch:
# same), so apt may upgrade a few of the build machine's packages to match. bookworm's
# libyaml-cpp-dev cannot be installed for two architectures at once: the target gets only the
# runtime library, libyaml-cpp0.7:<arch> (toolchain/yaml-cpp-multiarch/ uses it with the
# build machine's headers). Eigen is header-only: the build machine's libeigen3-dev
# (scripts/install-deps.sh) serves every architecture.
#
# arm64 also gets the kernel tests' guest (scripts/vm/, run-in-vm.sh --arch arm64):
# qemu-system-arm (qemu-system-aarch64), and the arm64 runtime libraries of the guest's ip and
# tc (iproute2:arm64, which scripts/vm/setup.sh extracts with dpkg-deb: the package itself
# cannot be installed next to the build machine's iproute2). The kernel and the guest's
# busybox, dash and can-utils are downloaded by setup.sh, not installed.
set -euo pipefail

archs=("$@")
[ ${#archs[@]} -gt 0 ] || archs=(arm64)

host_packages=(qemu-user dpkg-dev pkg-config)
target_packages=(libyaml-cpp0.7 libpng-dev libgtest-dev libgmock-dev libgpiod-dev
  libturbojpeg0-dev libsystemd-dev)

packages=("${host_packages[@]}")
new_archs=()
for arch in "${archs[@]}"; do
  case $arch in
    arm64)
      packages+=(g++-aarch64-linux-gnu qemu-system-arm)
      for p in libbpf1 libbsd0 libcap2 libdb5.3 libelf1 libmnl0 libselinux1 libtirpc3 \
        libxtables12; do
        packages+=("$p:arm64")
      done
      ;;
    armhf) packages+=(g++-arm-linux-gnueabihf) ;;
    *) echo "install-cross-deps: unknown architecture '$arch' (arm64, armhf)" >&2; exit 2 ;;
  esac
  if [ "$arch" != "$(dpkg --print-architecture)" ] &&
     ! dpkg --print-foreign-architectures | grep -qx "$arch"; then
    new_archs+=("$arch")
  fi
  for p in "${target_packages[@]}"; do packages+=("$p:$arch"); done
done

missing=()
native=$(dpkg --print-architecture)
for p in "${packages[@]}"; do
  # name:arch is one instance; a bare name must be the build machine's (or arch all). Not
  # dpkg -s: it refuses a name with two installed instances and accepts removed packages.
  case $p in
    *:*) query=$p pattern='^[a-z0-9]+ install ok installed$' ;;
    *) query=$p pattern="^($native|all) install ok installed\$" ;;
  esac
  if ! dpkg-query -W -f='${Architecture} ${Status}\n' "$query" 2>/dev/null |
       grep -Eq "$pattern"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ] && [ ${#new_archs[@]} -eq 0 ]; then
  echo "install-cross-deps: all ${#packages[@]} packages already installed (${archs[*]})"
  exit 0
fi

as_root=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
  else
    echo "install-cross-deps: not root and no sudo; run: dpkg --add-architecture" \
      "${archs[*]}; apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi

for arch in "${new_archs[@]}"; do
  echo "install-cross-deps: adding architecture $arch"
  "${as_root[@]}" dpkg --add-architecture "$arch"
done
echo "install-cross-deps: installing ${missing[*]}"
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
  "${missing[@]}"
