# tests/soak: the homing service lock-step on the simulator for a long simulated time
# (issue 9): heap, handoffs and per-frame cost at the start and at the end.

# soak-run DURATION_S [...]: prints a summary; exit 1 on heap growth over the bound, lost
# handoff messages, SAFE or a cycle not recovered.
add_executable(soak-run soak_run.cpp)
target_link_libraries(soak-run PRIVATE ssl::scenario_runner ssl::homing_service ssl::hal_mock
  ssl::sim_io ssl::warnings)
target_compile_definitions(soak-run PRIVATE SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Six simulated minutes (three occlusion cycles: the one-cycle warm-up and two measured; ~2.3
# min wall on an idle 2-core machine, the simulator's rendering is half of it): no heap growth
# after the warm-up, no lost handoffs, every occlusion recovered, never SAFE. It was eight
# minutes (four cycles) until the VM closed loop (issue 18) took CI's time; ssl_soak_2h below
# is the long one.
add_test(NAME ssl_soak_short COMMAND soak-run 360)
set_tests_properties(ssl_soak_short PROPERTIES LABELS integration TIMEOUT 900)

# Two simulated hours (~45 min wall idle, ~60 with a build beside it): label soak_long,
# excluded from the presets' test runs.
add_test(NAME ssl_soak_2h COMMAND soak-run 7200)
set_tests_properties(ssl_soak_2h PROPERTIES LABELS soak_long TIMEOUT 10800)
