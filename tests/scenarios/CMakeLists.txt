# tests/scenarios: the closed-loop scenarios of issue 7 (sim/scenarios/*.yaml), the homing
# service lock-step on the simulator with the paper's pass criteria (label scenario).

# The runner: builds the world, the SimHal and the service, runs them, records the truth.
add_library(ssl_scenario_runner STATIC scenario_runner.cpp)
add_library(ssl::scenario_runner ALIAS ssl_scenario_runner)
target_include_directories(ssl_scenario_runner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ssl_scenario_runner
  PUBLIC ssl::homing_service ssl::base
  PRIVATE ssl::telemetry ssl::hal_mock ssl::sim_io ssl::config ssl::yaml ssl::warnings)
target_compile_definitions(ssl_scenario_runner PRIVATE SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# scenario-run NAME [SEED]: one scenario's timeline, for looking into it (not a test).
add_executable(scenario-run scenario_run.cpp)
target_link_libraries(scenario-run PRIVATE ssl::scenario_runner ssl::warnings)
target_compile_definitions(scenario-run PRIVATE SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# scenario-family FAMILY: Monte-Carlo families of drawn worlds, judged like the scenarios
# (issue 16; figures in docs/measurements.md; not a test: minutes of CPU per family).
add_executable(scenario-family scenario_family.cpp)
target_link_libraries(scenario-family PRIVATE ssl::scenario_runner ssl::warnings)
target_compile_definitions(scenario-family PRIVATE SSL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                   SSL_BINARY_DIR="${PROJECT_BINARY_DIR}")

# The scenarios with their pass criteria: several seeds each, telemetry and plots under
# <build>/scenarios/.
ssl_add_test(ssl_scenario_test
  SOURCES scenario_test.cpp
  LIBS ssl::scenario_runner ssl::sim_io
  LABELS scenario)

# Scenario A at the paper's timings (300 s per seed): label scenario_long, outside the
# scenario label's ~15-minute budget.
ssl_add_test(ssl_scenario_long_test
  SOURCES scenario_test.cpp
  LIBS ssl::scenario_runner ssl::sim_io
  LABELS scenario_long)
target_compile_definitions(ssl_scenario_long_test PRIVATE SSL_SCENARIO_LONG)
