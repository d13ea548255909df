# tests/fuzz/: libFuzzer targets (preset fuzz), one per input format; scripts/ci-fuzz.sh runs
# each for a bounded time from its seed corpus in corpus/<target>/.
