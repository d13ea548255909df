#!/usr/bin/env bash
# CI fuzzing: builds the fuzz preset's libFuzzer targets (tests/fuzz/) and runs each for a
# bounded time from its seed corpus (tests/fuzz/corpus/<target>/); fails on any crash, leak,
# sanitizer report, FUZZ_CHECK failure or hang. Prints per target the executions and the final
# coverage (cov: edges, ft: features) libFuzzer reports.
#   SSL_FUZZ_SECONDS  time per target (default 30)
#   SSL_FUZZ_TARGETS  targets to run (default: all, space-separated names without _fuzzer)
# A crash leaves its input in build/fuzz/fuzz-run/<target>/crash-*: reproduce with
# `build/fuzz/tests/fuzz/<target>_fuzzer FILE`, fix, and add the input to a unit test.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${SSL_FUZZ_SECONDS:-30}"
read -r -a targets <<<"${SSL_FUZZ_TARGETS:-image_decode config_yaml calibration_yaml \
dronecan_decode dronecan_transfer dronecan_services candump_log v4l2_frame}"

cmake --preset fuzz
# The fuzz build preset's targets are every fuzzer; SSL_FUZZ_TARGETS only picks which to run.
cmake --build --preset fuzz

run_dir=build/fuzz/fuzz-run
rm -rf "$run_dir"
failed=()
summary=()
# One fuzzer per core (SSL_FUZZ_JOBS, 2 by default): each is single-threaded, and CI's budget
# is wall time.
jobs_at_once="${SSL_FUZZ_JOBS:-2}"
run_one() {
  local t="$1" dir="$run_dir/$1" status=0
  # New inputs go to the run's own corpus (first directory), never into the repository's.
  # -timeout: one input taking 20 s is a hang, reported as a failure.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
    UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "build/fuzz/tests/fuzz/${t}_fuzzer" -max_total_time="$seconds" -timeout=20 \
    -print_final_stats=1 -artifact_prefix="$dir/" "$dir/corpus" "tests/fuzz/corpus/$t" \
    >"$dir/log" 2>&1 || status=$?
  echo "$status" >"$dir/status"
}
running=0
for t in "${targets[@]}"; do
  mkdir -p "$run_dir/$t/corpus"
  echo "ci-fuzz: $t for ${seconds}s"
  run_one "$t" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs_at_once" ]; then
    wait -n
    running=$((running - 1))
  fi
done
wait
for t in "${targets[@]}"; do
  dir="$run_dir/$t"
  status=$(cat "$dir/status" 2>/dev/null || echo "no status")
  last=$(grep -E '^#[0-9]+' "$dir/log" | tail -n 1 || true)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$dir/log")
  cov=$(sed -n 's/.* cov: \([0-9]*\) ft: \([0-9]*\).*/cov \1 ft \2/p' <<<"$last")
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$dir/log")
  summary+=("$(printf '%-18s %10s execs %8s exec/s  %s' "$t" "${execs:-?}" "${rate:-?}" "${cov:-?}")")
  if [ "$status" != 0 ]; then
    failed+=("$t")
    echo "ci-fuzz: $t FAILED (exit $status); the end of its log ($dir/log):" >&2
    tail -n 40 "$dir/log" >&2
  fi
done

printf '%s\n' "ci-fuzz: ${seconds}s per target" "${summary[@]}"
if [ ${#failed[@]} -ne 0 ]; then
  echo "ci-fuzz: crashes in: ${failed[*]} (inputs in $run_dir/<target>/)" >&2
  exit 1
fi
