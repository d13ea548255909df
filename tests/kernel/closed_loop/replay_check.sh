#!/usr/bin/env bash
# kernel.closed_loop_replay: the record/replay round trip on the real path (issue 18). The VM's
# stand-off run (closed_loop_kernel_test) recorded auv-homing's camera and CAN traffic there;
# this replays the recording on the host, lock-step (--as-fast-as-possible), and compares its
# state changes with the ones the service printed in the VM: the same first change within 1 s
# and the same final state. The whole sequence is printed, not required: in the VM the service
# handled each frame 64-164 ms late (TCG), the replay at once, and one live run in four had a
# short ALIGN -> LOST -> ALIGN that its replay did not (docs/measurements.md).
#
# Usage: replay_check.sh AUV_HOMING RECORDING_DIR
# Exit: 0 as above; 1 otherwise (both printed); 77 no recording (the VM test did not run
# here: skipped), or 1 then with SSL_VM_REQUIRED=1.
set -euo pipefail
exe="$1"
rec="$2"
if [ ! -f "$rec/manifest.txt" ] && [ ! -f "$rec/vm-service.out" ]; then
  echo "replay_check: no recording in $rec (kernel.ssl_closed_loop_kernel_test did not run)" >&2
  [ "${SSL_VM_REQUIRED:-0}" = 1 ] && exit 1
  exit 77
fi
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
# The recording's copy of the VM's configuration; it names the calibration beside it.
"$exe" --config "$rec/service-config.yaml" --replay "$rec" --as-fast-as-possible \
  --telemetry none >"$out" 2>&1 || { cat "$out"; echo "replay_check: the replay failed" >&2; exit 1; }
# "T FROM -> TO" per change, from the "[   18.15 s] SEARCH -> ALIGN ..." lines.
changes() { grep -oE '^\[ *[0-9.]+ s\] [A-Z]+ -> [A-Z]+' "$1" | sed -E 's/^\[ *([0-9.]+) s\] /\1 /'; }
vm="$(changes "$rec/vm-service.out")"
replay="$(changes "$out")"
echo "in the VM:   $(echo "$vm" | cut -d' ' -f2- | paste -sd, -)"
echo "the replay:  $(echo "$replay" | cut -d' ' -f2- | paste -sd, -)"
grep -E '^auv-homing: (ran|replay)' "$out" || true
if [ -z "$vm" ] || [ -z "$replay" ]; then
  echo "replay_check: a run changed no state: nothing to compare" >&2
  exit 1
fi
first_vm="$(echo "$vm" | head -1)"
first_replay="$(echo "$replay" | head -1)"
last_vm="$(echo "$vm" | tail -1 | awk '{print $4}')"
last_replay="$(echo "$replay" | tail -1 | awk '{print $4}')"
ok=1
if [ "$(echo "$first_vm" | cut -d' ' -f2-)" != "$(echo "$first_replay" | cut -d' ' -f2-)" ] ||
  ! awk -v a="${first_vm%% *}" -v b="${first_replay%% *}" 'BEGIN { d = a - b; exit !(d < 1 && d > -1) }'; then
  echo "replay_check: the first change differs: '$first_vm' in the VM, '$first_replay' replayed" >&2
  ok=0
fi
if [ "$last_vm" != "$last_replay" ]; then
  echo "replay_check: the final state differs: $last_vm in the VM, $last_replay replayed" >&2
  ok=0
fi
[ "$ok" = 1 ] || exit 1
if [ "$vm" = "$replay" ] || [ "$(echo "$vm" | cut -d' ' -f2-)" = "$(echo "$replay" | cut -d' ' -f2-)" ]; then
  echo "replay_check: the same state sequence ($(echo "$vm" | wc -l) changes)"
else
  echo "replay_check: the same first change and final state; the sequences differ between"
fi
