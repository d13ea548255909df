# ssl::recording: record and replay (`auv-homing --record DIR`, `--replay DIR`): the recorder
# and its taps (a Camera and a CanBus that pass through and record), the manifest format and
# the replay HAL (a Camera, a CanBus and a clock driven by a recording).
find_package(Threads REQUIRED)
add_library(ssl_recording
  recording_manifest.cpp
  recorder.cpp
  replay_camera.cpp
  replay_can_bus.cpp
  replay_hal.cpp
)
add_library(ssl::recording ALIAS ssl_recording)
target_include_directories(ssl_recording PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(ssl_recording PUBLIC ssl::hal ssl::rt ssl::base
  PRIVATE ssl::io Threads::Threads ssl::warnings)
