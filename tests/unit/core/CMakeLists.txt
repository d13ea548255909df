# tests/unit/core: checks on core/ as a whole (what it may include and link).
ssl_add_test(ssl_core_purity_test SOURCES core_purity_test.cpp LABELS unit)
