# tests/unit/repo: checks on the repository as a whole (CI builds every preset).
ssl_add_test(ssl_ci_presets_test SOURCES ci_presets_test.cpp LABELS unit)
