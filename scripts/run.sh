#!/usr/bin/env bash
# Builds the release preset and runs the main job: ssl-detect on a rendered sample frame.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake --preset release
cmake --build --preset release

# Until the homing service exists, the main job is the detector demo.
out=build/release
build/release/app/ssl_detect/ssl-detect --sample "$out/sample.pgm" --debug-out "$out/debug"

echo
echo "run: sample frame       $out/sample.pgm"
echo "run: response map       $out/debug/sample.response.pgm"
echo "run: detection overlay  $out/debug/sample.overlay.png"
echo "run: the JSON line above lists the landmarks (x, y in pixels, score, radius_px, role)"
