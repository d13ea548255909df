#!/usr/bin/env bash
# The auv-homing .deb: its control data, its files, and its programs run from a folder it is
# unpacked into (dpkg -x), under qemu-user with that folder as root (see CMakeLists.txt).
# usage: package_test.sh DEB ARCH QEMU READELF VERSION WORKDIR (emptied; the root is WORKDIR/root)
set -euo pipefail
deb=$1 arch=$2 qemu=$3 readelf=$4 version=$5 work=$6

failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }
check() {  # check DESCRIPTION COMMAND...: the command must succeed
  local what=$1; shift
  if "$@"; then echo "ok: $what"; else fail "$what"; fi
}

[ -f "$deb" ] || { echo "FAIL: no package $deb (package.build)" >&2; exit 1; }
rm -rf "$work" && mkdir -p "$work"
root=$work/root

# Control data: name, architecture, library dependencies from dpkg-shlibdeps, the conffile.
field() { dpkg-deb -f "$deb" "$1"; }
check "Package is auv-homing" test "$(field Package)" = auv-homing
check "Version is $version" test "$(field Version)" = "$version"
check "Architecture is $arch" test "$(field Architecture)" = "$arch"
depends=$(field Depends)
echo "Depends: $depends"
depends_names=$(sed 's/ ([^)]*)//g; s/, */\n/g' <<<"$depends")
for lib in libc6 libstdc++6 libyaml-cpp0.7 libgpiod2 libturbojpeg0 libpng16-16 libsystemd0 \
           systemd; do
  check "Depends on $lib" grep -Fqx "$lib" <<<"$depends_names"
done
dpkg-deb -e "$deb" "$work/control"
check "conffile /etc/auv-homing/auv-homing.yaml" \
  grep -qx /etc/auv-homing/auv-homing.yaml "$work/control/conffiles"
for script in postinst prerm postrm; do
  check "$script is executable" test -x "$work/control/$script"
done

# Files, where the unit and the configuration expect them.
dpkg-deb -x "$deb" "$root"
for f in usr/bin/auv-homing usr/bin/ssl-detect usr/bin/ssl-target \
         usr/lib/systemd/system/auv-homing.service usr/lib/sysusers.d/auv-homing.conf \
         usr/lib/udev/rules.d/60-auv-homing.rules etc/auv-homing/auv-homing.yaml \
         usr/share/auv-homing/targets/a3-default.yaml \
         usr/share/auv-homing/cameras/default-640x480.yaml usr/share/doc/auv-homing/README.md; do
  check "installs /$f" test -f "$root/$f"
done
case $arch in
  amd64) machine='Advanced Micro Devices X86-64' ;;
  arm64) machine='AArch64' ;;
  armhf) machine='ARM' ;;
  *) machine='?' ;;
esac
check "/usr/bin/auv-homing is an $machine executable" \
  grep -Eq "Machine: +$machine\$" <<<"$("$readelf" -h "$root/usr/bin/auv-homing")"
check "/usr/bin/auv-homing is stripped" \
  bash -c "! '$readelf' -S '$root/usr/bin/auv-homing' | grep -q '\.debug_info'"
check "the configuration points at the installed target" \
  grep -q '^target: /usr/share/auv-homing/targets/a3-default.yaml' \
  "$root/etc/auv-homing/auv-homing.yaml"

run() { "$qemu" -L "$root" "$root/usr/bin/$1" "${@:2}"; }

# --version.
out=$(run auv-homing --version) || fail "auv-homing --version exited $?"
check "auv-homing --version prints 'auv-homing $version'" test "$out" = "auv-homing $version"

# The unit's ExecStartPre= exactly as installed: the configuration check systemd runs first.
unit=$root/usr/lib/systemd/system/auv-homing.service
pre=$(sed -n 's/^ExecStartPre=//p' "$unit")
read -r -a pre_argv <<<"$pre"
check "ExecStartPre= runs /usr/bin/auv-homing" test "${pre_argv[0]}" = /usr/bin/auv-homing
echo "ExecStartPre: ${pre_argv[*]}"
if out=$(run auv-homing "${pre_argv[@]:1}" 2>&1); then
  echo "$out"
  check "check-config: the installed configuration is OK (hal: linux)" \
    grep -q '^auv-homing: /etc/auv-homing/auv-homing.yaml: OK (hal: linux, camera 640x480' \
    <<<"$out"
else
  echo "$out"
  fail "ExecStartPre ($pre) exited non-zero"
fi
# And a broken configuration is refused with its file and line.
sed 's/^hal: linux/hal: bogus/' "$root/etc/auv-homing/auv-homing.yaml" >"$work/bad.yaml"
if out=$(run auv-homing --config "$work/bad.yaml" --check-config 2>&1); then
  fail "a configuration with 'hal: bogus' passed --check-config: $out"
else
  echo "$out"
  check "a bad configuration names its file and line" grep -q "bad.yaml:[0-9]*:" <<<"$out"
fi

# The sample target and camera from the package, through the packaged detector: a sample
# frame of the target at 1.5 m must give the three landmarks (one large, two small) and a
# full pose (case 3).
share=/usr/share/auv-homing
run ssl-target --target "$share/targets/a3-default.yaml" --svg "$work/target.svg" ||
  fail "ssl-target exited $?"
check "ssl-target writes the sample target's SVG" grep -q '<svg' "$work/target.svg"
if out=$(run ssl-detect --camera "$share/cameras/default-640x480.yaml" \
           --target "$share/targets/a3-default.yaml" --sample "$work/sample.pgm" 2>&1); then
  echo "$out"
  check "ssl-detect finds one large landmark" \
    test "$(grep -o '"role": "large"' <<<"$out" | wc -l)" -eq 1
  check "ssl-detect finds two small landmarks" \
    test "$(grep -o '"role": "small"' <<<"$out" | wc -l)" -eq 2
  check "ssl-detect estimates a full pose (case 3)" grep -q '"case": 3' <<<"$out"
else
  echo "$out"
  fail "ssl-detect --sample exited non-zero"
fi

if [ "$failures" -ne 0 ]; then
  echo "package_test: $failures check(s) failed" >&2
  exit 1
fi
echo "package_test: all checks passed ($arch)"
