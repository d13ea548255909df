// FUZZ_CHECK: a property a fuzz target asserts; a failure aborts, which libFuzzer reports.
#pragma once

#include <cstdio>
#include <cstdlib>

// Not assert(): the check must hold in every build type, and the message says which one.
#define FUZZ_CHECK(cond)                                                                 \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: FUZZ_CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                      \
    }                                                                                    \
  } while (false)
