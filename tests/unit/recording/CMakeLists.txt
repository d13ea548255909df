# tests/unit/recording: the recording's manifest format.
ssl_add_test(ssl_recording_manifest_test
  SOURCES recording_manifest_test.cpp
  LIBS ssl::recording
  LABELS unit)
