# tests/unit/rt: the lock-free handoffs and the loop timing. The two-thread stress tests have
find_package(Threads REQUIRED)
# their own label (tsan) so CI runs them under ThreadSanitizer: ctest --preset tsan -L tsan.
ssl_add_test(ssl_rt_test
  SOURCES spsc_ring_test.cpp triple_buffer_test.cpp
          latency_histogram_test.cpp loop_timer_test.cpp
  LIBS ssl::rt
  LABELS unit)
ssl_add_test(ssl_rt_stress_test
  SOURCES rt_stress_test.cpp
  LIBS ssl::rt Threads::Threads
  LABELS tsan)
