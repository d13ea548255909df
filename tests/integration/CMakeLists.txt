# tests/integration: the homing service on the simulator, lock-step (deterministic, no timing).
ssl_add_test(ssl_homing_service_test
  SOURCES homing_service_test.cpp
  LIBS ssl::homing_service ssl::hal_mock ssl::sim_io
  LABELS integration)

# Its own executable: it replaces the global operator new.
ssl_add_test(ssl_homing_service_alloc_test
  SOURCES homing_service_alloc_test.cpp
  LIBS ssl::homing_service ssl::hal_mock ssl::sim_io
  LABELS integration)

# The service's threads for real (what CI runs under ThreadSanitizer: label tsan).
ssl_add_test(ssl_homing_service_threads_test
  SOURCES homing_service_threads_test.cpp
  LIBS ssl::homing_service ssl::hal_mock ssl::sim_io
  LABELS tsan)

# The watchdog proves the whole loop: each thread stalled in turn stops WATCHDOG=1 (sent to a
# socket the test owns); READY=1 only after every thread ran. Threads: label tsan.
ssl_add_test(ssl_watchdog_threads_test
  SOURCES watchdog_threads_test.cpp
  LIBS ssl::homing_service ssl::hal_mock ssl::sim_io
  LABELS tsan)

# The failsafes through the whole service on the simulator: one fault injected per test.
ssl_add_test(ssl_failsafe_sim_test
  SOURCES failsafe_sim_test.cpp
  LIBS ssl::homing_service ssl::hal_mock ssl::sim_io
  LABELS integration)

# Record a simulated lock-step run, replay it to the same outputs; damaged recordings.
ssl_add_test(ssl_record_replay_test
  SOURCES record_replay_test.cpp
  LIBS ssl::homing_service ssl::recording ssl::hal_mock ssl::sim_io
  LABELS integration)

# The same through the executable: auv-homing --record, then --replay --as-fast-as-possible.
ssl_add_test(ssl_record_replay_cli_test
  SOURCES record_replay_cli_test.cpp
  LIBS
  LABELS integration)
add_dependencies(ssl_record_replay_cli_test auv-homing)
target_compile_definitions(ssl_record_replay_cli_test PRIVATE
  SSL_AUV_HOMING="$<TARGET_FILE:auv-homing>")

# auv-homing refuses configuration files writable by others (and the --insecure-files escape).
ssl_add_test(ssl_config_security_cli_test
  SOURCES config_security_cli_test.cpp
  LIBS
  LABELS integration)
add_dependencies(ssl_config_security_cli_test auv-homing)
target_compile_definitions(ssl_config_security_cli_test PRIVATE
  SSL_AUV_HOMING="$<TARGET_FILE:auv-homing>")

# The DroneCAN node services through the service on the simulator: a tool node on the bus
# tunes the stand-off live, is refused the contact threshold while armed, saves.
ssl_add_test(ssl_node_services_sim_test
  SOURCES node_services_sim_test.cpp
  LIBS ssl::homing_service ssl::hal_mock ssl::sim_io ssl::config
  LABELS integration)
