# yaml-cpp for a Debian multiarch cross build (see ../debian-multiarch.cmake): the imported
# target `yaml-cpp`, as the package's own configuration names it, made from the target's
# runtime library (libyaml-cpp0.7:<arch>) and the build machine's architecture-independent
# headers (libyaml-cpp-dev).
file(GLOB _ssl_yaml_cpp_lib "/usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libyaml-cpp.so.*.*.*")
if(NOT _ssl_yaml_cpp_lib)
  set(yaml-cpp_FOUND FALSE)
  set(yaml-cpp_NOT_FOUND_MESSAGE
    "no /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/libyaml-cpp.so.*: install the target's "
    "libyaml-cpp0.7 (scripts/ci-cross.sh does)")
  return()
endif()
if(NOT EXISTS /usr/include/yaml-cpp/yaml.h)
  set(yaml-cpp_FOUND FALSE)
  set(yaml-cpp_NOT_FOUND_MESSAGE "no /usr/include/yaml-cpp/yaml.h: install libyaml-cpp-dev")
  return()
endif()
list(GET _ssl_yaml_cpp_lib 0 _ssl_yaml_cpp_lib)
# libyaml-cpp.so.0.7.0 -> version 0.7.0, soname libyaml-cpp.so.0.7.
string(REGEX REPLACE ".*\\.so\\.([0-9]+\\.[0-9]+)\\.([0-9]+)$" "\\1.\\2" yaml-cpp_VERSION
  "${_ssl_yaml_cpp_lib}")
string(REGEX REPLACE "\\.[0-9]+$" "" _ssl_yaml_cpp_soname "${_ssl_yaml_cpp_lib}")
get_filename_component(_ssl_yaml_cpp_soname "${_ssl_yaml_cpp_soname}" NAME)
if(NOT TARGET yaml-cpp)
  add_library(yaml-cpp SHARED IMPORTED)
  set_target_properties(yaml-cpp PROPERTIES
    IMPORTED_LOCATION "${_ssl_yaml_cpp_lib}"
    IMPORTED_SONAME "${_ssl_yaml_cpp_soname}"
    INTERFACE_INCLUDE_DIRECTORIES /usr/include)
endif()
set(YAML_CPP_INCLUDE_DIR /usr/include)
set(YAML_CPP_LIBRARIES yaml-cpp)
unset(_ssl_yaml_cpp_lib)
unset(_ssl_yaml_cpp_soname)
