# ssl-bench: Google Benchmark suite for the detection kernels, with ratios against baselines.
find_package(benchmark REQUIRED)
add_executable(ssl-bench ssl_bench.cpp)
target_link_libraries(ssl-bench PRIVATE ssl::ssl ssl::render benchmark::benchmark ssl::warnings)
