#!/usr/bin/env bash
# One-time set-up of the kernel-test VM: Debian kernel, out-of-tree gpio-sim, initramfs (cached).
#
# Usage: scripts/vm/setup.sh [--arch amd64|arm64] [--print-dir] [--reuse]
#   --arch       the guest's Debian architecture (default amd64; $SSL_VM_ARCH). arm64 is the
#                vehicle's: Debian's linux-image-arm64, booted by qemu-system-aarch64 -M virt
#                for the aarch64 cross build's kernel tests (run-in-vm.sh --arch arm64)
#   --print-dir  print the set-up's directory on stdout
#   --reuse      take the current set-up if the scripts have not changed since it was made,
#                without asking apt (run-in-vm.sh: ctest's kernel.vm_setup did the check)
#
# Everything is cached under $SSL_VM_CACHE (default ~/.cache/ssl-homing/vm), never in git:
#   debs/                       the downloaded .deb files (image, headers, kbuild, source,
#                               v4l2loopback-dkms; for arm64 also busybox-static, dash,
#                               iproute2, can-utils), shared by both guest architectures
#   <KV>/root/, <KV>/gpio-sim/  during set-up only: the extracted image and headers packages,
#                               and gpio-sim, gpio-mockup, irq_sim and v4l2loopback built
#                               out of tree (<KV>/arm64-packages/: the unpacked arm64 tools)
#   <KV>/vmlinuz, initrd.img    what qemu boots (all that is kept of a set-up)
#   <KV>/ready                  stamp: written last, holds a hash of this script and init.sh
#   current, current-arm64      symlink to the <KV> that run-in-vm.sh boots (per guest arch)
#
# arm64 on an amd64 build machine (multiarch arm64 enabled by scripts/install-cross-deps.sh):
# - the kernel, its modules and linux-headers-<KV> are the :arm64 packages (apt-get download,
#   no install); linux-headers-<abi>-common and linux-source are architecture-independent and
#   linux-kbuild is the build machine's own (Multi-Arch: foreign: its fixdep, modpost... run
#   here), so the out-of-tree modules cross-compile with ARCH=arm64
#   CROSS_COMPILE=aarch64-linux-gnu- against the arm64 headers, as for amd64 otherwise.
#   Debian's arm64 kernel lacks gpio-sim, gpio-mockup and irq_sim too (CONFIG_GPIO_SIM is not
#   set) and has vcan, vivid, 9p, configfs as modules, like amd64.
# - the host's programs are amd64 binaries the guest cannot run. The initramfs gets arm64
#   ones, extracted with dpkg-deb from their :arm64 packages (never installed over the
#   host's): busybox-static (/init's shell and tools), dash (/bin/sh of cmd.sh and of the
#   tests' system() and popen(), bound over the host's in the guest: not busybox, whose sh
#   runs its own applets before PATH, and busybox tc cannot add a qdisc) and the tools the
#   kernel tests run: ip, tc (iproute2) and candump, cansend (can-utils). These are linked to
#   the host's arm64 multiarch libraries (libbpf1:arm64..., install-cross-deps.sh), checked
#   here with readelf.
#
# The kernel is the one behind Debian's linux-image-amd64 metapackage, resolved with apt-cache
# on every run (its ABI number moves with security updates); headers and source are fetched at
# exactly the same version. When apt cannot be reached, the last complete set-up is used.
# Exit codes: 0 ready, 77 the kernel cannot be obtained (callers report a skip), 1 other error.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cache="${SSL_VM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/ssl-homing/vm}"
print_dir=0
reuse=0
arch="${SSL_VM_ARCH:-amd64}"
args=("$@")
while [ $# -gt 0 ]; do
  case "$1" in
    --arch) arch="$2"; shift ;;
    --print-dir) print_dir=1 ;;
    --reuse) reuse=1 ;;
    *) echo "vm-setup: unknown option $1" >&2; exit 2 ;;
  esac
  shift
done

log() { echo "vm-setup: $*" >&2; }
unavailable() {
  log "$*"
  exit 77
}

# Per guest architecture: the kernel flavour, the suffix of its arch-specific packages, the
# cross compiler of the out-of-tree modules and the name of the current set-up's link.
case "$arch" in
  amd64) flavour=amd64 sfx="" make_args=() current=current ;;
  arm64)
    flavour=arm64 sfx=":arm64" current=current-arm64
    make_args=(ARCH=arm64 CROSS_COMPILE=aarch64-linux-gnu-)
    command -v aarch64-linux-gnu-gcc-12 >/dev/null 2>&1 ||
      unavailable "aarch64-linux-gnu-gcc-12 not found (run scripts/install-cross-deps.sh arm64)"
    ;;
  *) unavailable "no kernel-test VM for architecture '$arch' (amd64, arm64)" ;;
esac

for tool in apt-cache apt-get dpkg-deb depmod modprobe cpio gzip make readelf; do
  command -v "$tool" >/dev/null 2>&1 || unavailable "'$tool' not found (run scripts/install-deps.sh)"
done
# The initramfs has no libraries: its busybox must be the static one (package busybox-static;
# for arm64 the :arm64 package's, extracted below).
if [ "$arch" = amd64 ]; then
  [ -x /bin/busybox ] && ! ldd /bin/busybox >/dev/null 2>&1 ||
    unavailable "/bin/busybox is missing or not static: install busybox-static (scripts/install-deps.sh)"
fi

mkdir -p "$cache/debs"
exec 9>"$cache/.lock"
flock 9 # concurrent ctest jobs: one sets up, the others wait and reuse it

# The stamp ties a set-up to the scripts that made it: editing init.sh rebuilds the initramfs.
recipe_hash="$(cat "$here/setup.sh" "$here/init.sh" | sha256sum | cut -c1-16)"

if [ "$reuse" = 1 ] && [ -f "$cache/$current/ready" ] &&
  [ "$(cut -d' ' -f2 "$cache/$current/ready")" = "$recipe_hash" ]; then
  [ "$print_dir" = 1 ] && readlink -f "$cache/$current"
  exit 0
fi

use_previous() {
  if [ -f "$cache/$current/ready" ]; then
    log "$* - using the previous set-up $(readlink "$cache/$current")"
    [ "$print_dir" = 1 ] && readlink -f "$cache/$current"
    exit 0
  fi
  unavailable "$* and no previous set-up exists in $cache"
}

# --- Resolve the kernel behind the metapackage -----------------------------------------------
resolve() {
  apt-cache depends "linux-image-$flavour$sfx" 2>/dev/null |
    sed -n "s/^ *Depends: \\(linux-image-[0-9][^ :]*-$flavour\\)\\($sfx\\)\\?\$/\\1/p" |
    head -n1 || true
}
image_pkg="${SSL_VM_KERNEL_PACKAGE:-$(resolve)}"
if [ -z "$image_pkg" ] && [ "$(id -u)" -eq 0 ]; then
  log "apt lists are empty: apt-get update"
  apt-get update -qq >&2 || true
  image_pkg="$(resolve)"
fi
[ -n "$image_pkg" ] || use_previous "cannot resolve linux-image-$flavour with apt-cache"
kv="${image_pkg#linux-image-}" # e.g. 6.1.0-58-amd64
# The other packages built or unpacked into the set-up. v4l2loopback (Debian's DKMS source
# package, built here without DKMS): a V4L2 device fed by the test itself, for what vivid
# cannot send (MJPEG, short frames). arm64: the guest's own programs (see the top).
aux=(v4l2loopback-dkms)
[ "$arch" = arm64 ] && aux+=(busybox-static:arm64 dash:arm64 iproute2:arm64 can-utils:arm64)
# Candidate versions in one apt-cache call (each call takes 1-3 s here).
declare -A candidate
while read -r name v; do candidate[$name]="$v"; done < <(
  apt-cache show --no-all-versions "$image_pkg$sfx" "${aux[@]}" 2>/dev/null |
    awk '/^Package: / { p = $2 } /^Version: / { print p, $2 }' || true)
version="${candidate[$image_pkg]:-}"
[ -n "$version" ] || use_previous "no version for $image_pkg"
series="$(echo "$kv" | cut -d. -f1-2)" # 6.1
abi="${kv%-"$flavour"}"                # 6.1.0-58
kdir="$cache/$kv"

if [ -f "$kdir/ready" ] && [ "$(cat "$kdir/ready")" = "$version $recipe_hash" ]; then
  ln -sfn "$kv" "$cache/$current"
  [ "$print_dir" = 1 ] && echo "$kdir"
  exit 0
fi

elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
t_start=$(date +%s.%N)
log "setting up $image_pkg $version in $kdir"

# --- Download (apt-get download: no install, no root needed for the packages themselves) -----
# name -> the start of its .deb's file name (apt-get download writes an epoch's ':' as %3a).
declare -A deb_prefix
specs=()
want() { # want NAME[:ARCH] VERSION
  local name="${1%%:*}" v="$2"
  [[ "$v" == *:* ]] && v="${v%%:*}%3a${v#*:}"
  deb_prefix[$name]="${name}_${v}_"
  specs+=("$1=$2")
}
deb() { # the downloaded .deb of NAME
  local f
  for f in "${deb_prefix[$1]}"*.deb; do [ -f "$f" ] && echo "$f" && return 0; done
  return 1
}
want "$image_pkg$sfx" "$version"
want "linux-headers-$kv$sfx" "$version"
want "linux-headers-$abi-common" "$version"
want "linux-kbuild-$series" "$version" # the build machine's: its tools run here
want "linux-source-$series" "$version"
for p in "${aux[@]}"; do
  v="${candidate[${p%%:*}]:-}"
  [ -n "$v" ] || use_previous "no version for $p"
  want "$p" "$v"
done
cd "$cache/debs"
need=()
for spec in "${specs[@]}"; do
  name="${spec%%=*}"
  deb "${name%%:*}" >/dev/null || need+=("$spec")
done
if [ ${#need[@]} -gt 0 ]; then
  log "apt-get download ${need[*]}"
  # As root apt drops to _apt for downloads; a private directory makes it warn, harmlessly.
  apt-get download "${need[@]}" 2>&1 | grep -v -e 'unsandboxed' >&2 ||
    true
  for spec in "${need[@]}"; do
    name="${spec%%=*}"
    if ! deb "${name%%:*}" >/dev/null; then
      # Stale apt lists name packages the mirror no longer has: refresh once and start over.
      if [ "$(id -u)" -eq 0 ] && [ "${SSL_VM_APT_UPDATED:-0}" = 0 ]; then
        log "apt-get download $spec failed: apt-get update, then again"
        apt-get update -qq >&2 || true
        SSL_VM_APT_UPDATED=1 exec "$here/setup.sh" "${args[@]}"
      fi
      use_previous "apt-get download $spec failed"
    fi
  done
fi
t_download=$(date +%s.%N)

# --- Extract the image and headers -----------------------------------------------------------
rm -rf "$kdir"
mkdir -p "$kdir/root"
for p in "$image_pkg" "linux-headers-$kv" "linux-headers-$abi-common" "linux-kbuild-$series"; do
  dpkg-deb -x "$(deb "$p")" "$kdir/root"
done
headers="$kdir/root/usr/src/linux-headers-$kv"
# The arch headers' Makefile includes the common one by absolute path: point it at our copy.
sed -i "s|^include /usr/src/|include $kdir/root/usr/src/|" "$headers/Makefile"

# --- gpio-sim, gpio-mockup and irq_sim out of tree (Debian's kernel has none of them) --------
# Only four files are taken from linux-source; nothing of it is kept but the built modules.
src="$kdir/gpio-sim"
mkdir -p "$src"
dpkg-deb --fsys-tarfile "$(deb "linux-source-$series")" |
  tar -xO "./usr/src/linux-source-$series.tar.xz" | xz -dc |
  tar -x -C "$src" --strip-components=3 \
    "linux-source-$series/drivers/gpio/gpio-sim.c" \
    "linux-source-$series/drivers/gpio/gpio-mockup.c" \
    "linux-source-$series/drivers/gpio/gpiolib.h" \
    "linux-source-$series/kernel/irq/irq_sim.c"
# irq_to_desc() is not exported to modules in 6.1; generic_handle_irq() does the same lookup.
# irq_sim is built-in only upstream, so it has no MODULE_LICENSE and would not load.
sed -i 's/handle_simple_irq(irq_to_desc(irqnum));/generic_handle_irq(irqnum);/' "$src/irq_sim.c"
grep -q 'generic_handle_irq(irqnum);' "$src/irq_sim.c" || {
  log "irq_sim.c changed upstream: the irq_to_desc patch no longer applies"
  exit 1
}
sed -i '0,/^#include/s//#include <linux\/module.h>\n#include/' "$src/irq_sim.c"
echo 'MODULE_LICENSE("GPL");' >>"$src/irq_sim.c"
dpkg-deb --fsys-tarfile "$(deb v4l2loopback-dkms)" |
  tar -x -C "$src" --wildcards --strip-components=4 './usr/src/v4l2loopback-*/v4l2loopback*'
echo 'obj-m := irq_sim.o gpio-sim.o gpio-mockup.o v4l2loopback.o' >"$src/Kbuild"
make -s -C "$headers" M="$src" "${make_args[@]}" modules >"$src/build.log" 2>&1 || {
  cat "$src/build.log" >&2
  log "building gpio-sim failed"
  exit 1
}
mods="$kdir/root/lib/modules/$kv"
mkdir -p "$mods/extra"
cp "$src/irq_sim.ko" "$src/gpio-sim.ko" "$src/gpio-mockup.ko" "$src/v4l2loopback.ko" "$mods/extra/"
depmod -b "$kdir/root" "$kv"
t_modules=$(date +%s.%N)

# --- Initramfs: busybox, the modules in dependency order, /init ------------------------------
# virtio_pci + 9p reach the host's /, then CAN (sch_tbf: a queue that fills, for ENOBUFS),
# V4L2 (vivid, v4l2loopback) and GPIO (gpio-sim).
wanted=(virtio_pci 9pnet_virtio 9p vcan can-raw can-bcm sch_tbf vivid v4l2loopback configfs
  gpio-sim)
ird="$kdir/initramfs"
mkdir -p "$ird"/{bin,dev,proc,sys,host,lib/modules}
if [ "$arch" = amd64 ]; then
  cp /bin/busybox "$ird/bin/busybox"
else
  # The guest's programs (see the top of this file): /tools goes into the chroot at boot.
  pkgroot="$kdir/arm64-packages"
  mkdir -p "$pkgroot" "$ird/tools"
  for p in busybox-static dash iproute2 can-utils; do dpkg-deb -x "$(deb "$p")" "$pkgroot"; done
  cp "$pkgroot/bin/busybox" "$ird/bin/busybox"
  for t in bin/dash bin/ip sbin/tc usr/bin/candump usr/bin/cansend; do
    cp "$pkgroot/$t" "$ird/tools/"
    # Their libraries come from the host's / (arm64 multiarch): missing ones fail here, not
    # as a puzzling test failure in the guest.
    for lib in $(readelf -d "$pkgroot/$t" | sed -n 's/.*(NEEDED).*\[\(.*\)\]/\1/p'); do
      [ -e "/lib/aarch64-linux-gnu/$lib" ] || [ -e "/usr/lib/aarch64-linux-gnu/$lib" ] || {
        log "$t needs $lib for arm64, which is not installed: run scripts/install-cross-deps.sh arm64"
        exit 1
      }
    done
  done
  readelf -l "$ird/bin/busybox" | grep -q 'Requesting program interpreter' && {
    log "busybox-static:arm64's busybox is not static"
    exit 1
  }
  rm -rf "$pkgroot"
fi
: >"$ird/modules.order"
for m in "${wanted[@]}"; do
  modprobe -d "$kdir/root" -S "$kv" --show-depends "$m" | while read -r cmd path _; do
    [ "$cmd" = insmod ] || continue
    rel="${path#"$kdir/root"}"
    grep -qxF "$rel" "$ird/modules.order" && continue
    mkdir -p "$ird$(dirname "$rel")"
    cp "$path" "$ird$rel" # not stripped: stripping drops Debian's module signatures
    echo "$rel" >>"$ird/modules.order"
  done
done
[ "$(wc -l <"$ird/modules.order")" -gt 20 ] || {
  log "module list looks wrong:"
  cat "$ird/modules.order" >&2
  exit 1
}
cp "$here/init.sh" "$ird/init"
chmod 755 "$ird/init" "$ird/bin/busybox"
[ -d "$ird/tools" ] && chmod 755 "$ird"/tools/*
(cd "$ird" && find . | sort | cpio -o -H newc --quiet) | gzip -1 >"$kdir/initrd.img"
cp "$kdir/root/boot/vmlinuz-$kv" "$kdir/vmlinuz"
# Only what qemu boots is kept (the extracted packages are ~500 MB; the .debs stay for a rebuild).
rm -rf "$ird" "$kdir/root" "$src"
t_end=$(date +%s.%N)

echo "$version $recipe_hash" >"$kdir/ready"
ln -sfn "$kv" "$cache/$current"
# Older kernels' packages are not needed any more (the set-ups themselves stay, small); the
# other guest architecture's current kernel may be another version and shares some of them.
keep=("$version")
for r in "$cache"/current*/ready; do [ -f "$r" ] && keep+=("$(cut -d' ' -f1 "$r")"); done
for f in "$cache"/debs/linux-*.deb; do
  v="$(basename "$f" | cut -d_ -f2)"
  printf '%s\n' "${keep[@]}" | grep -qxF "$v" || rm -f "$f"
done
# Older versions of the other packages (v4l2loopback-dkms, the arm64 tools).
for name in "${!deb_prefix[@]}"; do
  case "$name" in linux-*) continue ;; esac
  for f in "$cache/debs/${name}_"*.deb; do
    case "$f" in "$cache/debs/${deb_prefix[$name]}"*) ;; *) rm -f "$f" ;; esac
  done
done
log "ready in $(elapsed "$t_start" "$t_end") s (download $(elapsed "$t_start" "$t_download") s," \
  "extract + gpio-sim $(elapsed "$t_download" "$t_modules") s, initramfs" \
  "$(elapsed "$t_modules" "$t_end") s, $(du -h "$kdir/initrd.img" | cut -f1))"
[ "$print_dir" = 1 ] && echo "$kdir"
exit 0
