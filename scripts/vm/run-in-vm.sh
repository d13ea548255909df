#!/usr/bin/env bash
# Runs one command inside the kernel-test VM (stock Debian kernel with vcan, vivid, gpio-sim).
#
# Usage: scripts/vm/run-in-vm.sh [--arch amd64|arm64] [--share DIR]... [--timeout S] [--]
#          COMMAND [ARGS...]
#
# The VM sees the host's / read-only and chroots into it, so COMMAND is an ordinary host
# binary or script (a test built in build/default, ctest, candump...). It runs in the current
# directory. Each --share DIR (and each entry of the colon-separated $SSL_VM_SHARES) is
# mounted writable at the same absolute path, which ctest and GoogleTest need for their
# output files. Variables GTEST_*, ASAN_*, UBSAN_*, LSAN_* and the names listed in
# $SSL_VM_ENV are passed to COMMAND; inside, SSL_IN_VM=1 and SSL_VM_* describe the devices.
#
# --arch (default amd64, or $SSL_VM_ARCH) picks the guest: amd64 is qemu-system-x86_64 -M q35;
# arm64 is qemu-system-aarch64 -M virt -cpu cortex-a57 with Debian's arm64 kernel (package
# qemu-system-arm, scripts/install-cross-deps.sh arm64), for the aarch64 cross build's tests:
# COMMAND is then an arm64 binary (its libraries are the host's arm64 multiarch ones), run by
# the guest's busybox sh, with the guest's ip, tc, candump and cansend first in PATH (init.sh).
#
# Exit code: COMMAND's; 77 when the VM cannot run here (no qemu, no kernel) so that ctest
# reports a skip, or 1 instead when SSL_VM_REQUIRED=1 (CI); 124 on timeout; 125 when the VM
# failed before COMMAND ran.
# Environment: SSL_VM_CACHE (see setup.sh); SSL_VM_ACCEL=tcg|kvm|auto (default tcg: on the
# development machines /dev/kvm opens but a KVM guest made no progress in 300 s; auto takes
# KVM when /dev/kvm is usable); SSL_VM_SMP (vCPUs, 1: two were slower under TCG, 14.1 s
# against 7.8 s for the same run); SSL_VM_MEM_MB (1024); SSL_VM_KEEP=1 keeps the run
# directory; SSL_VM_QEMU (the qemu binary, for testing the skip path).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
timeout_s=300
arch="${SSL_VM_ARCH:-amd64}"
shares=()
IFS=: read -r -a env_shares <<<"${SSL_VM_SHARES:-}"
for s in "${env_shares[@]}"; do [ -n "$s" ] && shares+=("$s"); done
while [ $# -gt 0 ]; do
  case "$1" in
    --arch) arch="$2"; shift 2 ;;
    --share) shares+=("$2"); shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --) shift; break ;;
    -*) echo "run-in-vm: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
[ $# -gt 0 ] || { sed -n '3,4p' "$0" >&2; exit 2; }

unavailable() {
  if [ "${SSL_VM_REQUIRED:-0}" = 1 ]; then
    echo "run-in-vm: FAIL: $* (SSL_VM_REQUIRED=1)" >&2
    exit 1
  fi
  echo "run-in-vm: SKIP: $*" >&2
  exit 77
}

case "$arch" in
  amd64)
    qemu_default="qemu-system-x86_64"
    qemu_pkg="qemu-system-x86 (scripts/install-deps.sh)"
    ;;
  arm64)
    qemu_default="qemu-system-aarch64"
    qemu_pkg="qemu-system-arm (scripts/install-cross-deps.sh arm64)"
    ;;
  *) unavailable "no kernel-test VM for architecture '$arch' (amd64, arm64)" ;;
esac
qemu="${SSL_VM_QEMU:-$qemu_default}"
command -v "$qemu" >/dev/null 2>&1 || unavailable "$qemu not found: install $qemu_pkg"

set +e
kdir="$("$here/setup.sh" --arch "$arch" --print-dir --reuse)"
rc=$?
set -e
[ $rc -eq 77 ] && unavailable "the test kernel cannot be obtained (see the vm-setup lines above)"
[ $rc -eq 0 ] || { echo "run-in-vm: VM set-up failed" >&2; exit 1; }

run="$(mktemp -d "${TMPDIR:-/tmp}/ssl-vm-run.XXXXXX")"
cleanup() { [ "${SSL_VM_KEEP:-0}" = 1 ] || rm -rf "$run"; }
trap cleanup EXIT

# --- What the guest runs: cmd.sh (bash from the host's /), and the writable shares ----------
virtfs=(-virtfs "local,path=/,mount_tag=hostroot,security_model=none,readonly=on,multidevs=remap"
  -virtfs "local,path=$run,mount_tag=vmrun,security_model=none,multidevs=remap")
: >"$run/mounts"
i=0
for s in "${shares[@]}"; do
  s="$(cd "$s" && pwd -P)"
  case "$s" in *[[:space:]]*) echo "run-in-vm: share path with spaces: $s" >&2; exit 2 ;; esac
  virtfs+=(-virtfs "local,path=$s,mount_tag=share$i,security_model=none,multidevs=remap")
  echo "share$i $s" >>"$run/mounts"
  i=$((i + 1))
done
# POSIX sh (the host's bash runs it, or an arm64 guest's busybox sh): single-quoted words.
q() { printf "'%s'" "$(printf '%s' "$1" | sed "s/'/'\\\\''/g")"; }
{
  echo "#!/bin/sh"
  # SSL_VM_PATH: the guest's own tools, set by init.sh when the host's do not run there.
  # shellcheck disable=SC2016 # expanded by cmd.sh in the guest
  echo 'export PATH=${SSL_VM_PATH:+$SSL_VM_PATH:}/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin'
  echo "export HOME=/tmp LANG=C.UTF-8"
  for name in $(compgen -e); do
    case "$name" in
      GTEST_* | ASAN_* | UBSAN_* | LSAN_*) echo "export $name=$(q "${!name}")" ;;
    esac
  done
  for name in ${SSL_VM_ENV:-}; do echo "export $name=$(q "${!name:-}")"; done
  echo "cd $(q "$(pwd -P)") || exit 126"
  printf 'exec'
  for a in "$@"; do printf ' %s' "$(q "$a")"; done
  echo
} >"$run/cmd.sh"
chmod 755 "$run/cmd.sh"

# --- Boot -------------------------------------------------------------------------------------
accel="${SSL_VM_ACCEL:-tcg}"
if [ "$accel" = auto ]; then
  if [ -r /dev/kvm ] && [ -w /dev/kvm ]; then accel=kvm; else accel=tcg; fi
fi
[ "$arch" = "$(dpkg --print-architecture 2>/dev/null || echo amd64)" ] || accel=tcg
case "$accel" in
  kvm) accel_args=(-accel kvm -cpu host) ;;
  tcg) accel_args=(-accel tcg -cpu max) ;;
  *) echo "run-in-vm: SSL_VM_ACCEL must be auto, kvm or tcg" >&2; exit 2 ;;
esac
if [ "$arch" = arm64 ]; then
  # virt: no firmware step (qemu loads the kernel's Image itself), PL011 serial, virtio-pci
  # for the 9p shares. cortex-a57: the board class (ARMv8.0-A, NEON), cheaper under TCG than max.
  [ "$accel" = tcg ] && accel_args=(-accel tcg -cpu cortex-a57)
  machine=(-machine virt "${accel_args[@]}")
  console=ttyAMA0
else
  # -nic none: no network, and no iPXE option ROM to load. qboot instead of SeaBIOS: 4 s less
  # under TCG (SeaBIOS itself takes them).
  machine=(-machine q35 "${accel_args[@]}")
  [ -f /usr/share/qemu/qboot.rom ] && machine+=(-bios qboot.rom)
  console=ttyS0
fi

t0=$(date +%s.%N)
set +e
# The serial console is the output.
timeout --kill-after=10 "$timeout_s" "$qemu" "${machine[@]}" \
  -nic none -smp "${SSL_VM_SMP:-1}" -m "${SSL_VM_MEM_MB:-1024}" -display none -serial stdio \
  -no-reboot \
  -kernel "$kdir/vmlinuz" -initrd "$kdir/initrd.img" \
  -append "console=$console quiet loglevel=4 panic=-1" \
  "${virtfs[@]}" </dev/null 2>&1 | tr -d '\r'
qemu_rc=${PIPESTATUS[0]}
set -e
t1=$(date +%s.%N)
took="$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.1f", b - a }')"

if [ "$qemu_rc" -eq 124 ] || [ "$qemu_rc" -eq 137 ]; then
  echo "run-in-vm: FAIL: timed out after ${timeout_s} s ($accel): $*" >&2
  exit 124
fi
if [ ! -s "$run/rc" ]; then
  echo "run-in-vm: FAIL: the VM stopped (qemu exit $qemu_rc) before '$*' finished" >&2
  exit 125
fi
rc="$(cat "$run/rc")"
echo "run-in-vm: '$*' exited $rc; boot to result ${took} s ($arch $accel, kernel $(basename "$kdir"))"
exit "$rc"
