# app/: executables and the support libraries only executables (and tests) use.
add_subdirectory(yaml)
add_subdirectory(common)
add_subdirectory(recording)
add_subdirectory(config)
add_subdirectory(sim_io)
add_subdirectory(ssl_detect)
add_subdirectory(ssl_target)
add_subdirectory(auv_homing)
