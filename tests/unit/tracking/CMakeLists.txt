ssl_add_test(ssl_tracker_sequences_test
  SOURCES tracker_sequences_test.cpp
  LIBS ssl::tracking
  LABELS integration)
