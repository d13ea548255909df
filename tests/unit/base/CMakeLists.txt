# tests/unit/base: the value types shared by every module.
ssl_add_test(ssl_base_test
  SOURCES image_digest_test.cpp xoshiro256_test.cpp
  LIBS ssl::base
  LABELS unit)

# core/ includes only the standard library (no threads, clocks or files), Eigen and itself.
ssl_add_test(ssl_core_purity_test SOURCES core_purity_test.cpp LABELS unit)
