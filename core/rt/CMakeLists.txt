# ssl::rt: lock-free handoffs (SPSC ring, triple buffer) and loop timing. Pure: no
# threads are started and no clock is read here; the caller passes time in.
add_library(ssl_rt
  latency_histogram.cpp
  loop_timer.cpp
)
add_library(ssl::rt ALIAS ssl_rt)
target_include_directories(ssl_rt PUBLIC ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(ssl_rt PUBLIC ssl::base PRIVATE ssl::warnings)
target_compile_features(ssl_rt PUBLIC cxx_std_20)
