#!/usr/bin/env bash
# kernel.closed_loop_replay: the record/replay round trip on the real path (issue 18). The VM's
# stand-off run (closed_loop_kernel_test) recorded auv-homing's camera and CAN traffic there;
# this replays the recording on the host, lock-step (--as-fast-as-possible), and compares the
# sequence of state changes with the one the service printed in the VM.
#
# Usage: replay_check.sh AUV_HOMING RECORDING_DIR
# Exit: 0 same sequence; 1 different (both printed); 77 no recording (the VM test did not run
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
states() { grep -oE '\] [A-Z]+ -> [A-Z]+' "$1" | sed 's/^\] //'; }
vm="$(states "$rec/vm-service.out")"
replay="$(states "$out")"
echo "in the VM:   $(echo "$vm" | paste -sd, -)"
echo "the replay:  $(echo "$replay" | paste -sd, -)"
grep -E '^auv-homing: (ran|replay)' "$out" || true
if [ -z "$vm" ]; then
  echo "replay_check: the VM's run changed no state: nothing to compare" >&2
  exit 1
fi
if [ "$vm" != "$replay" ]; then
  echo "replay_check: the replay's state sequence differs from the VM run's" >&2
  exit 1
fi
echo "replay_check: same state sequence ($(echo "$vm" | wc -l) changes)"
