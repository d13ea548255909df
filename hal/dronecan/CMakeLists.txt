# ssl::dronecan: the DroneCAN (UAVCAN v0) transport (CAN ids, tail bytes, multi-frame transfers
# and their reassembly), the node (NodeStatus, the monitor of the others) and the messages the
# vehicle speaks, on hal's CanBus. Written from the specification; fixed memory.
add_library(ssl_dronecan
  src/bit_stream.cpp
  src/float16.cpp
  src/transfer_encoder.cpp
  src/transfer_receiver.cpp
  src/msg/ahrs.cpp
  src/msg/air_data.cpp
  src/msg/esc.cpp
  src/msg/debug_log.cpp
  src/msg/dynamic_node_id.cpp
  src/msg/node_info.cpp
  src/msg/param.cpp
  src/msg/protocol.cpp
  src/msg/restart_node.cpp
  src/node.cpp
  src/node_monitor.cpp
)
add_library(ssl::dronecan ALIAS ssl_dronecan)
target_include_directories(ssl_dronecan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_dronecan PUBLIC ssl::hal ssl::base PRIVATE ssl::warnings)
