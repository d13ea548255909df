# systemd/: what `cmake --install` (and the .deb) put on the vehicle besides the binary: the unit,
# its user (sysusers.d), the gpio group's udev rule, the configuration and the sample target and
# calibrations it points at. Two components: `systemd` and `config`.

install(FILES auv-homing.service DESTINATION lib/systemd/system COMPONENT systemd)
install(FILES auv-homing.sysusers DESTINATION lib/sysusers.d RENAME auv-homing.conf
  COMPONENT systemd)
install(FILES 60-auv-homing.rules DESTINATION lib/udev/rules.d COMPONENT systemd)

# Samples: share/auv-homing/{cameras,targets}.
install(FILES
  ${PROJECT_SOURCE_DIR}/data/cameras/default-640x480.yaml
  ${PROJECT_SOURCE_DIR}/data/cameras/example-ros-plumb-bob.yaml
  DESTINATION ${CMAKE_INSTALL_DATADIR}/auv-homing/cameras COMPONENT config)
install(FILES
  ${PROJECT_SOURCE_DIR}/data/targets/a3-default.yaml
  ${PROJECT_SOURCE_DIR}/data/targets/a1-long-range.yaml
  DESTINATION ${CMAKE_INSTALL_DATADIR}/auv-homing/targets COMPONENT config)

# The configuration: config/auv-homing-vehicle.yaml with its ../data/ paths pointed at the
# installed samples. Rewritten and placed at install time, so its folder and its paths follow
# `cmake --install --prefix` and CPack's /usr: /etc/auv-homing for the /usr prefix (as
# GNUInstallDirs does), else PREFIX/etc/auv-homing. file(INSTALL) adds DESTDIR itself.
set(ssl_installed_config ${CMAKE_CURRENT_BINARY_DIR}/auv-homing.installed.yaml)
install(CODE "
  file(READ \"${PROJECT_SOURCE_DIR}/config/auv-homing-vehicle.yaml\" text)
  set(share \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/auv-homing\")
  string(REPLACE \"../data/\" \"\${share}/\" text \"\${text}\")
  file(WRITE \"${ssl_installed_config}\" \"\${text}\")
  if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
    set(etc /etc)
  else()
    set(etc \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_SYSCONFDIR}\")
  endif()
  file(INSTALL DESTINATION \"\${etc}/auv-homing\" TYPE FILE RENAME auv-homing.yaml
    FILES \"${ssl_installed_config}\")
" COMPONENT config)
