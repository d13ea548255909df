#!/usr/bin/env bash
# One-time set-up of the kernel-test VM: Debian kernel, out-of-tree gpio-sim, initramfs (cached).
#
# Usage: scripts/vm/setup.sh [--print-dir] [--reuse]
#   --print-dir  print the set-up's directory on stdout
#   --reuse      take the current set-up if the scripts have not changed since it was made,
#                without asking apt (run-in-vm.sh: ctest's kernel.vm_setup did the check)
#
# Everything is cached under $SSL_VM_CACHE (default ~/.cache/ssl-homing/vm), never in git:
#   debs/                       the downloaded .deb files (image, headers, kbuild, source)
#   <KV>/root/, <KV>/gpio-sim/  during set-up only: the extracted image and headers packages,
#                               and gpio-sim, gpio-mockup, irq_sim and v4l2loopback built
#                               out of tree
#   <KV>/vmlinuz, initrd.img    what qemu boots (all that is kept of a set-up)
#   <KV>/ready                  stamp: written last, holds a hash of this script and init.sh
#   current                     symlink to the <KV> that run-in-vm.sh boots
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
for arg in "$@"; do
  case "$arg" in
    --print-dir) print_dir=1 ;;
    --reuse) reuse=1 ;;
    *) echo "vm-setup: unknown option $arg" >&2; exit 2 ;;
  esac
done

log() { echo "vm-setup: $*" >&2; }
unavailable() {
  log "$*"
  exit 77
}

for tool in apt-cache apt-get dpkg-deb depmod modprobe cpio gzip make; do
  command -v "$tool" >/dev/null 2>&1 || unavailable "'$tool' not found (run scripts/install-deps.sh)"
done
# The initramfs has no libraries: its busybox must be the static one (package busybox-static).
[ -x /bin/busybox ] && ! ldd /bin/busybox >/dev/null 2>&1 ||
  unavailable "/bin/busybox is missing or not static: install busybox-static (scripts/install-deps.sh)"

mkdir -p "$cache/debs"
exec 9>"$cache/.lock"
flock 9 # concurrent ctest jobs: one sets up, the others wait and reuse it

# The stamp ties a set-up to the scripts that made it: editing init.sh rebuilds the initramfs.
recipe_hash="$(cat "$here/setup.sh" "$here/init.sh" | sha256sum | cut -c1-16)"

if [ "$reuse" = 1 ] && [ -f "$cache/current/ready" ] &&
  [ "$(cut -d' ' -f2 "$cache/current/ready")" = "$recipe_hash" ]; then
  [ "$print_dir" = 1 ] && readlink -f "$cache/current"
  exit 0
fi

use_previous() {
  if [ -f "$cache/current/ready" ]; then
    log "$* - using the previous set-up $(readlink "$cache/current")"
    [ "$print_dir" = 1 ] && readlink -f "$cache/current"
    exit 0
  fi
  unavailable "$* and no previous set-up exists in $cache"
}

# --- Resolve the kernel behind the metapackage -----------------------------------------------
resolve() {
  apt-cache depends linux-image-amd64 2>/dev/null |
    sed -n 's/^ *Depends: \(linux-image-[0-9][^ ]*-amd64\)$/\1/p' | head -n1 || true
}
image_pkg="${SSL_VM_KERNEL_PACKAGE:-$(resolve)}"
if [ -z "$image_pkg" ] && [ "$(id -u)" -eq 0 ]; then
  log "apt lists are empty: apt-get update"
  apt-get update -qq >&2 || true
  image_pkg="$(resolve)"
fi
[ -n "$image_pkg" ] || use_previous "cannot resolve linux-image-amd64 with apt-cache"
kv="${image_pkg#linux-image-}" # e.g. 6.1.0-58-amd64
version="$(apt-cache show --no-all-versions "$image_pkg" 2>/dev/null |
  sed -n 's/^Version: //p' | head -n1 || true)"
[ -n "$version" ] || use_previous "no version for $image_pkg"
series="$(echo "$kv" | cut -d. -f1-2)" # 6.1
abi="${kv%-amd64}"                      # 6.1.0-58
kdir="$cache/$kv"

if [ -f "$kdir/ready" ] && [ "$(cat "$kdir/ready")" = "$version $recipe_hash" ]; then
  ln -sfn "$kv" "$cache/current"
  [ "$print_dir" = 1 ] && echo "$kdir"
  exit 0
fi

elapsed() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }
t_start=$(date +%s.%N)
log "setting up $image_pkg $version in $kdir"

# --- Download (apt-get download: no install, no root needed for the packages themselves) -----
pkgs=("$image_pkg" "linux-headers-$kv" "linux-headers-$abi-common" "linux-kbuild-$series"
  "linux-source-$series")
# v4l2loopback (Debian's DKMS source package, built here without DKMS): a V4L2 device fed by
# the test itself, for what vivid cannot send (MJPEG, short frames).
loopback_version="$(apt-cache show --no-all-versions v4l2loopback-dkms 2>/dev/null |
  sed -n 's/^Version: //p' | head -n1 || true)"
[ -n "$loopback_version" ] || use_previous "no version for v4l2loopback-dkms"
cd "$cache/debs"
need=()
for p in "${pkgs[@]}"; do
  ls "${p}_${version}_"*.deb >/dev/null 2>&1 || need+=("$p=$version")
done
ls "v4l2loopback-dkms_${loopback_version#*:}_"*.deb >/dev/null 2>&1 ||
  need+=("v4l2loopback-dkms=$loopback_version")
if [ ${#need[@]} -gt 0 ]; then
  log "apt-get download ${need[*]}"
  # As root apt drops to _apt for downloads; a private directory makes it warn, harmlessly.
  apt-get download "${need[@]}" 2>&1 | grep -v -e 'unsandboxed' >&2 ||
    true
  for p in "${pkgs[@]}" v4l2loopback-dkms; do
    v="$version"
    [ "$p" = v4l2loopback-dkms ] && v="${loopback_version#*:}"
    if ! ls "${p}_${v}_"*.deb >/dev/null 2>&1; then
      # Stale apt lists name packages the mirror no longer has: refresh once and start over.
      if [ "$(id -u)" -eq 0 ] && [ "${SSL_VM_APT_UPDATED:-0}" = 0 ]; then
        log "apt-get download $p=$version failed: apt-get update, then again"
        apt-get update -qq >&2 || true
        SSL_VM_APT_UPDATED=1 exec "$here/setup.sh" "$@"
      fi
      use_previous "apt-get download $p=$v failed"
    fi
  done
fi
t_download=$(date +%s.%N)

# --- Extract the image and headers -----------------------------------------------------------
rm -rf "$kdir"
mkdir -p "$kdir/root"
for p in "${pkgs[@]:0:4}"; do
  dpkg-deb -x "${p}_${version}_"*.deb "$kdir/root"
done
headers="$kdir/root/usr/src/linux-headers-$kv"
# The arch headers' Makefile includes the common one by absolute path: point it at our copy.
sed -i "s|^include /usr/src/|include $kdir/root/usr/src/|" "$headers/Makefile"

# --- gpio-sim, gpio-mockup and irq_sim out of tree (Debian's kernel has none of them) --------
# Only four files are taken from linux-source; nothing of it is kept but the built modules.
src="$kdir/gpio-sim"
mkdir -p "$src"
dpkg-deb --fsys-tarfile "linux-source-${series}_${version}_all.deb" |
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
dpkg-deb --fsys-tarfile "v4l2loopback-dkms_${loopback_version#*:}_all.deb" |
  tar -x -C "$src" --wildcards --strip-components=4 './usr/src/v4l2loopback-*/v4l2loopback*'
echo 'obj-m := irq_sim.o gpio-sim.o gpio-mockup.o v4l2loopback.o' >"$src/Kbuild"
make -s -C "$headers" M="$src" modules >"$src/build.log" 2>&1 || {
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
cp /bin/busybox "$ird/bin/busybox"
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
(cd "$ird" && find . | sort | cpio -o -H newc --quiet) | gzip -1 >"$kdir/initrd.img"
cp "$kdir/root/boot/vmlinuz-$kv" "$kdir/vmlinuz"
# Only what qemu boots is kept (the extracted packages are ~500 MB; the .debs stay for a rebuild).
rm -rf "$ird" "$kdir/root" "$src"
t_end=$(date +%s.%N)

echo "$version $recipe_hash" >"$kdir/ready"
ln -sfn "$kv" "$cache/current"
# Older kernels' packages are not needed any more (the set-ups themselves stay, small).
find "$cache/debs" -name '*.deb' ! -name "*_${version}_*" -delete
log "ready in $(elapsed "$t_start" "$t_end") s (download $(elapsed "$t_start" "$t_download") s," \
  "extract + gpio-sim $(elapsed "$t_download" "$t_modules") s, initramfs" \
  "$(elapsed "$t_modules" "$t_end") s, $(du -h "$kdir/initrd.img" | cut -f1))"
[ "$print_dir" = 1 ] && echo "$kdir"
exit 0
