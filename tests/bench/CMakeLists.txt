# ssl-bench: Google Benchmark suite for the detection kernels, with ratios against baselines.
find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
add_executable(ssl-bench ssl_bench.cpp)
target_link_libraries(ssl-bench PRIVATE ssl::detect ssl::render ssl::os_support Threads::Threads
  benchmark::benchmark ssl::warnings)

# p3p-bench: the P3P solver's time per solve, and pose estimation (P3P + ranking, with and
# without refinement) per frame.
add_executable(p3p-bench p3p_bench.cpp)
target_link_libraries(p3p-bench PRIVATE ssl::geometry ssl::render benchmark::benchmark
  ssl::warnings)

# rt-bench: SpscRing / TripleBuffer throughput against a mutex + std::deque baseline.
find_package(Threads REQUIRED)
add_executable(rt-bench rt_bench.cpp)
target_link_libraries(rt-bench PRIVATE ssl::rt benchmark::benchmark Threads::Threads ssl::warnings)

# can-bench: DroneCAN RawCommand encode + send (mock bus) and reassembly.
add_executable(can-bench can_bench.cpp)
target_link_libraries(can-bench PRIVATE ssl::vehicle ssl::hal_mock benchmark::benchmark ssl::warnings)

# sim-bench: the simulator's camera frame (per supersampling), integration step, simulated second.
add_executable(sim-bench sim_bench.cpp)
target_link_libraries(sim-bench PRIVATE ssl::sim ssl::sim_io ssl::sim_hal ssl::vehicle benchmark::benchmark
  ssl::warnings)
target_compile_definitions(sim-bench PRIVATE SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# ssl-driver-bench: V4L2 capture latency and CPU per frame, CAN RawCommand encode + send.
# Needs vivid and vcan0: run it in the VM (scripts/vm/run-in-vm.sh), see the source.
add_executable(ssl-driver-bench driver_bench.cpp)
pkg_check_modules(TURBOJPEG_BENCH REQUIRED IMPORTED_TARGET libturbojpeg)
target_link_libraries(ssl-driver-bench PRIVATE ssl::v4l2 ssl::socketcan ssl::dronecan
  PkgConfig::TURBOJPEG_BENCH benchmark::benchmark ssl::warnings)
# service-support-bench: a telemetry row, loading the configuration files, an sd_notify ping.
add_executable(service-support-bench service_support_bench.cpp)
target_link_libraries(service-support-bench PRIVATE ssl::telemetry ssl::os_support
  ssl::service_config benchmark::benchmark ssl::warnings)
target_compile_definitions(service-support-bench PRIVATE SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# tracker-bench: the particle filter's step time (predict + update + estimate) per particle count.
add_executable(tracker-bench tracker_bench.cpp)
target_link_libraries(tracker-bench PRIVATE ssl::tracking benchmark::benchmark ssl::warnings)
# service-bench: the homing service on the simulator in real time for a fixed number of
# frames: latency p50/p99 (full and ROI frames), CPU per frame, peak RSS, against the goals.
add_executable(service-bench service_bench.cpp)
target_link_libraries(service-bench PRIVATE ssl::homing_service ssl::hal_mock ssl::sim_io
  benchmark::benchmark ssl::warnings)
target_compile_definitions(service-bench PRIVATE SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# record-bench: recording's costs: the vision thread's tap against a plain copy, PNG (default,
# fast) and raw encode + write per frame, a replay's decode.
add_executable(record-bench record_bench.cpp)
target_link_libraries(record-bench PRIVATE ssl::recording ssl::io ssl::sim ssl::sim_io
  benchmark::benchmark ssl::warnings)
target_compile_definitions(record-bench PRIVATE SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# ssl_benchmarks: every benchmark program (the release build preset builds these and the
# programs, not the test suites: the benchmarks are measured at -O3, the tests run elsewhere).
add_custom_target(ssl_benchmarks)
add_dependencies(ssl_benchmarks ssl-bench p3p-bench rt-bench can-bench sim-bench ssl-driver-bench
  service-support-bench tracker-bench service-bench record-bench)
