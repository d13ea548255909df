ssl_add_test(ssl_hal_interfaces_test SOURCES interfaces_test.cpp LIBS ssl::hal LABELS unit)
ssl_add_test(ssl_frame_pool_test SOURCES frame_pool_test.cpp LIBS ssl::hal LABELS unit)
ssl_add_test(ssl_dronecan_codec_test SOURCES dronecan_codec_test.cpp LIBS ssl::dronecan LABELS unit)
ssl_add_test(ssl_transfer_receiver_test SOURCES transfer_receiver_test.cpp LIBS ssl::dronecan LABELS unit)
ssl_add_test(ssl_dronecan_node_test SOURCES node_test.cpp LIBS ssl::dronecan ssl::hal_mock LABELS unit)
ssl_add_test(ssl_dronecan_node_services_test SOURCES node_services_test.cpp
  LIBS ssl::dronecan ssl::hal_mock LABELS unit)
ssl_add_test(ssl_rx_check_test SOURCES rx_check_test.cpp LIBS ssl::hal LABELS unit)
ssl_add_test(ssl_hal_mocks_test SOURCES mocks_test.cpp LIBS ssl::hal_mock LABELS unit)
ssl_add_test(ssl_hal_vehicle_test SOURCES vehicle_test.cpp LIBS ssl::vehicle ssl::hal_mock LABELS unit)
ssl_add_test(ssl_candump_log_test SOURCES candump_log_test.cpp LIBS ssl::hal LABELS unit)
# Replaces the global operator new to count allocations: must be its own executable.
ssl_add_test(ssl_hal_alloc_test SOURCES hal_alloc_test.cpp LIBS ssl::vehicle ssl::hal_mock LABELS unit)
ssl_add_test(ssl_hal_purity_test SOURCES hal_purity_test.cpp LABELS unit)
# The node-service and protocol messages, each checked against pydronecan's bytes.
ssl_add_test(ssl_dronecan_node_info_msg_test SOURCES dronecan_node_info_msg_test.cpp
  LIBS ssl::dronecan LABELS unit)
ssl_add_test(ssl_dronecan_param_msg_test SOURCES dronecan_param_msg_test.cpp
  LIBS ssl::dronecan LABELS unit)
ssl_add_test(ssl_dronecan_log_allocation_msg_test SOURCES dronecan_log_allocation_msg_test.cpp
  LIBS ssl::dronecan LABELS unit)
