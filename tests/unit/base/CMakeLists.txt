# tests/unit/base: the value types shared by every module.
ssl_add_test(ssl_base_test
  SOURCES image_digest_test.cpp xoshiro256_test.cpp
  LIBS ssl::base
  LABELS unit)
