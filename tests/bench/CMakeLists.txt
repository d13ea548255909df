# ssl-bench: Google Benchmark suite for the detection kernels, with ratios against baselines.
find_package(benchmark REQUIRED)
add_executable(ssl-bench ssl_bench.cpp)
target_link_libraries(ssl-bench PRIVATE ssl::ssl ssl::render benchmark::benchmark ssl::warnings)

# p3p-bench: the P3P solver's time per solve.
add_executable(p3p-bench p3p_bench.cpp)
target_link_libraries(p3p-bench PRIVATE ssl::geometry benchmark::benchmark ssl::warnings)

# tracker-bench: the particle filter's step time (predict + update + estimate) per particle count.
add_executable(tracker-bench tracker_bench.cpp)
target_link_libraries(tracker-bench PRIVATE ssl::tracking benchmark::benchmark ssl::warnings)
