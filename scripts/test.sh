#!/usr/bin/env bash
# Builds the developer preset and runs every test (unit and quality); non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."

scripts/install-deps.sh
cmake --preset default
cmake --build --preset default
ctest --preset default
