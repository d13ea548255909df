# tests/unit/recording: the recording's manifest format.
ssl_add_test(ssl_recording_manifest_test
  SOURCES recording_manifest_test.cpp
  LIBS ssl::recording
  LABELS unit)

# The recorder's handoff under threads: a vision and a CAN producer against the writer thread
# (what CI runs under ThreadSanitizer: label tsan).
ssl_add_test(ssl_recorder_threads_test
  SOURCES recorder_threads_test.cpp
  LIBS ssl::recording ssl::io ssl::hal
  LABELS tsan)

# A paced replay's feeder against a vision and a CAN consumer thread (label tsan).
ssl_add_test(ssl_replay_threads_test
  SOURCES replay_threads_test.cpp
  LIBS ssl::recording ssl::hal
  LABELS tsan)
