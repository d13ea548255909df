#!/bin/busybox sh
# /init of the kernel-test VM: load the drivers, set up vcan0 and a gpio-sim chip, run the test.
#
# Runs as PID 1 from the initramfs that scripts/vm/setup.sh builds. The host's / arrives
# read-only over virtio-9p (tag hostroot) and becomes the test's root through chroot, so the
# project's normal, dynamically linked test binaries run unchanged. The run directory (tag
# vmrun) holds cmd.sh (what to run) and mounts (writable shares: "TAG PATH" lines, mounted at
# the same absolute path as on the host); the exit code goes back in vmrun/rc and on the
# console as the line "ssl-vm: result rc=N".
#
# A guest of another architecture than the host (arm64 on amd64: scripts/vm/setup.sh --arch
# arm64) cannot run the host's bash, sh, ip, tc or candump; the test binaries themselves are
# the guest's (cross-compiled) and find their libraries in the host's multiarch folders. The
# initramfs then holds the guest's own /tools (dash, ip, tc, candump, cansend): they are copied
# to /run/ssl-vm-tools in the chroot, first in PATH, and dash is bound over the host's /bin/sh
# (which runs cmd.sh; system() and popen() run /bin/sh by absolute path).
/bin/busybox --install -s /bin
export PATH=/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t devtmpfs dev /dev
# Kernel messages at warning level and above only: the console is the test's output.
echo 4 >/proc/sys/kernel/printk

fail() {
  echo "ssl-vm: init: $*"
  echo "ssl-vm: result rc=125"
  poweroff -f
}

kv="$(uname -r)"
while read -r ko; do
  args=""
  case "$ko" in
    # One vivid instance with only the video capture node: /dev/video0. Error injection
    # controls (Disconnect, Inject V4L2_BUF_FLAG_ERROR) are on by default (no_error_inj=0).
    */vivid.ko) args="n_devs=1 node_types=0x1" ;;
    # Two loopback devices the tests feed themselves: /dev/video10 (MJPEG), /dev/video11.
    */v4l2loopback.ko) args="devices=2 video_nr=10,11 max_buffers=4" ;;
  esac
  # shellcheck disable=SC2086
  insmod "$ko" $args || fail "insmod $ko failed"
done </modules.order

# 9p shares: the host's / (read-only), the run directory and the writable build directories.
p9="trans=virtio,version=9p2000.L,msize=262144"
mount -t 9p -o "$p9,ro" hostroot /host || fail "cannot mount the host's / over 9p"
for d in run tmp var/tmp; do mount -t tmpfs tmpfs "/host/$d" || fail "tmpfs on /$d"; done
mkdir -p /host/run/ssl-vm
mount -t 9p -o "$p9" vmrun /host/run/ssl-vm || fail "cannot mount the run directory"
while read -r tag path; do
  [ -n "$tag" ] || continue
  # A share under /tmp, /run or /var/tmp lands on the tmpfs mounted there above: make its
  # mount point (elsewhere it exists on the host's /, and mkdir -p leaves it be).
  mkdir -p "/host$path" 2>/dev/null
  mount -t 9p -o "$p9" "$tag" "/host$path" || fail "cannot mount $tag at $path"
done </host/run/ssl-vm/mounts
mount -t proc proc /host/proc
mount -t sysfs sys /host/sys
mount -t devtmpfs dev /host/dev
mount -t configfs configfs /host/sys/kernel/config || fail "configfs"
mount -t debugfs debugfs /host/sys/kernel/debug 2>/dev/null

# CAN: one virtual bus.
ip link add dev vcan0 type vcan || fail "ip link add vcan0"
ip link set up vcan0 || fail "ip link set up vcan0"

# GPIO: one simulated chip with 8 lines, 0-3 named (the tests look lines up by name too).
sim=/host/sys/kernel/config/gpio-sim/ssl-sim
mkdir -p "$sim/bank0" || fail "gpio-sim configfs"
echo 8 >"$sim/bank0/num_lines"
for i in 0 1 2 3; do
  mkdir "$sim/bank0/line$i"
  echo "ssl-line$i" >"$sim/bank0/line$i/name"
done
echo 1 >"$sim/live" || fail "gpio-sim: cannot bring the chip live"
chip="$(cat "$sim/bank0/chip_name")"
dev_name="$(cat "$sim/dev_name")"
[ -c "/dev/$chip" ] || fail "gpio-sim: /dev/$chip missing"

# What the tests need to know, and the proof that they run here and not on the host.
export SSL_IN_VM=1
export SSL_VM_KERNEL="$kv"
export SSL_VM_VIDEO=/dev/video0
export SSL_VM_LOOPBACK=/dev/video10,/dev/video11
export SSL_VM_CAN=vcan0
export SSL_VM_GPIOCHIP="$chip"
export SSL_VM_GPIO_SIM_SYSFS="/sys/devices/platform/$dev_name/$chip"
for v in /dev/video0 /dev/video10 /dev/video11; do [ -c "$v" ] || fail "$v missing"; done
echo "ssl-vm: ready: kernel $kv, /dev/video0 (vivid), /dev/video10-11 (loopback), vcan0, $chip ($dev_name)"

if ! chroot /host /bin/sh -c : 2>/dev/null; then
  [ -x /tools/dash ] || fail "the host's /bin/sh does not run here and the initramfs has no /tools"
  t=/host/run/ssl-vm-tools
  mkdir -p "$t" || fail "mkdir $t"
  cp /tools/* "$t/" || fail "cannot copy the guest's tools"
  ln -s dash "$t/sh"
  mount -o bind "$t/dash" /host/bin/sh || fail "cannot bind dash over /bin/sh"
  chroot /host /bin/sh -c : || fail "the guest's dash does not run in the chroot"
  export SSL_VM_PATH=/run/ssl-vm-tools
  echo "ssl-vm: guest tools first in PATH, dash as /bin/sh: $(ls /tools | tr '\n' ' ')"
fi

chroot /host /bin/sh /run/ssl-vm/cmd.sh
rc=$?
echo "$rc" >/host/run/ssl-vm/rc
sync
echo "ssl-vm: result rc=$rc"
poweroff -f
