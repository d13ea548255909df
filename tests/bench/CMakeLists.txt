# ssl-bench: Google Benchmark suite for the detection kernels, with ratios against baselines.
find_package(benchmark REQUIRED)
add_executable(ssl-bench ssl_bench.cpp)
target_link_libraries(ssl-bench PRIVATE ssl::ssl ssl::render benchmark::benchmark ssl::warnings)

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
target_link_libraries(can-bench PRIVATE ssl::hal ssl::hal_mock benchmark::benchmark ssl::warnings)

# service-support-bench: a telemetry row, loading the configuration files, an sd_notify ping.
add_executable(service-support-bench service_support_bench.cpp)
target_link_libraries(service-support-bench PRIVATE ssl::telemetry ssl::os_support
  ssl::service_config benchmark::benchmark ssl::warnings)
target_compile_definitions(service-support-bench PRIVATE SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
