# packaging/: the auv-homing .deb (CPack): the binaries, the systemd unit, its user and udev
# rule, the default configuration as a conffile under /etc, the sample target and calibrations.
#
#   cmake --build build/<preset> --target package    (or: cpack --preset <preset>)
#
# gives build/<preset>/auv-homing_<version>_<arch>.deb; <arch> is the build machine's
# (dpkg --print-architecture) or the cross toolchain's SSL_DEB_ARCHITECTURE (toolchain/).
# tests/package/ installs it into a folder and runs it.

# Everything installs relative to the prefix except the configuration, which goes to /etc for
# the /usr prefix (systemd/CMakeLists.txt): CPack installs with DESTDIR and the real prefix so
# that the configuration's paths are the installed ones (/usr/share/auv-homing/...).
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME auv-homing)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "AUV vision-based target homing service (ssl-homing)")
string(CONCAT CPACK_PACKAGE_DESCRIPTION
  "Detects a printed target of three self-similar landmarks in camera frames, estimates its\n"
  "pose, tracks it with a particle filter fed by the IMU and steers the thrusters to dock.\n"
  "Runs as the systemd service auv-homing.service (V4L2 camera, SocketCAN/DroneCAN,\n"
  "libgpiod). Also ships ssl-detect (offline detection) and ssl-target (prints the target).")
set(CPACK_PACKAGE_CONTACT "ssl-homing maintainers <ssl-homing@invalid>")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
if(SSL_DEB_ARCHITECTURE)
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE ${SSL_DEB_ARCHITECTURE})
endif()
# Library dependencies from dpkg-shlibdeps (libyaml-cpp0.7, libgpiod2, libturbojpeg0...), run
# for the package's architecture (cpack_project_config.cmake); the unit needs systemd.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "systemd")
set(CPACK_PROJECT_CONFIG_FILE ${CMAKE_CURRENT_BINARY_DIR}/cpack_project_config.cmake)
configure_file(cpack_project_config.cmake.in cpack_project_config.cmake @ONLY)

# The configuration is a conffile: an upgrade keeps the vehicle's edits (dpkg asks).
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/conffiles "/etc/auv-homing/auv-homing.yaml\n")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${CMAKE_CURRENT_BINARY_DIR}/conffiles
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/postinst
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/prerm
  ${CMAKE_CURRENT_SOURCE_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

# The unit's Documentation= (file:///usr/share/doc/auv-homing/README.md).
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/auv-homing
  COMPONENT config)
set(CPACK_COMPONENTS_ALL runtime systemd config)

include(CPack)
