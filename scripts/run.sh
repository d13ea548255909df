#!/usr/bin/env bash
# Builds the release preset and runs the main job: the homing service (auv-homing) against
# the built-in simulator in real time: the paper's experiment A (the 10 m tank: search,
# acquire, hold a 2 m stand-off), printing the state changes as they happen.
# Arguments go to auv-homing (e.g. --duration 300, --world FILE, --lockstep); see --help.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake --preset release
cmake --build --preset release --target auv-homing   # the main job needs only the service

args=("$@")
if [ ${#args[@]} -eq 0 ]; then args=(--duration 120); fi
exec build/release/app/auv_homing/auv-homing "${args[@]}"
