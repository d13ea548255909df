# ssl::v4l2: hal::Camera on V4L2 capture devices; MJPEG decoded with libjpeg-turbo. And the
# output side (V4l2Output), which the simulator bridge writes its frames into.
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET libturbojpeg)
add_library(ssl_v4l2
  src/buffer_check.cpp
  src/frame_conversion.cpp
  src/luma_copy.cpp
  src/mjpeg_decoder.cpp
  src/pixel_format.cpp
  src/v4l2_camera.cpp
  src/v4l2_device.cpp
  src/v4l2_output.cpp
)
add_library(ssl::v4l2 ALIAS ssl_v4l2)
target_include_directories(ssl_v4l2 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_v4l2 PUBLIC ssl::hal ssl::base ssl::driver_support
  PRIVATE PkgConfig::TURBOJPEG ssl::warnings)
