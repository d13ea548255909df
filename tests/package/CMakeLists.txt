# tests/package: the .deb as the vehicle gets it. package.build runs cpack; package.install
# unpacks the .deb into a folder (dpkg -x) and runs the packaged programs from it under
# qemu-user with that folder as their root (-L: the emulator resolves absolute paths inside
# the folder first, so the installed /etc/auv-homing/auv-homing.yaml and its
# /usr/share/auv-homing/ paths are the package's, while the shared libraries come from the
# build machine's multiarch folders). Cross builds use the toolchain's emulator; a native
# build runs its own architecture's qemu (qemu-x86_64), for the same root semantics.
find_program(SSL_DPKG_DEB dpkg-deb REQUIRED)
find_program(SSL_READELF NAMES ${CMAKE_READELF} readelf REQUIRED)
if(CMAKE_CROSSCOMPILING_EMULATOR)
  set(ssl_package_qemu ${CMAKE_CROSSCOMPILING_EMULATOR})
else()
  find_program(SSL_PACKAGE_QEMU qemu-${CMAKE_SYSTEM_PROCESSOR} REQUIRED)
  set(ssl_package_qemu ${SSL_PACKAGE_QEMU})
endif()
if(SSL_DEB_ARCHITECTURE)
  set(ssl_deb_arch ${SSL_DEB_ARCHITECTURE})
else()
  execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE ssl_deb_arch
    OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
endif()
set(ssl_deb ${CMAKE_CURRENT_BINARY_DIR}/out/auv-homing_${PROJECT_VERSION}_${ssl_deb_arch}.deb)

add_test(NAME package.build
  COMMAND ${CMAKE_CPACK_COMMAND} --config ${PROJECT_BINARY_DIR}/CPackConfig.cmake
    -B ${CMAKE_CURRENT_BINARY_DIR}/out)
set_tests_properties(package.build PROPERTIES LABELS package FIXTURES_SETUP ssl_deb
  TIMEOUT 600)
add_test(NAME package.install
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh ${ssl_deb} ${ssl_deb_arch}
    ${ssl_package_qemu} ${SSL_READELF} ${PROJECT_VERSION} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(package.install PROPERTIES LABELS package FIXTURES_REQUIRED ssl_deb
  TIMEOUT 600)
