# sim/: the simulated world (vehicle physics, water, target, sensors, camera). ssl::sim is pure
# (standard library, Eigen and core only: no I/O, no clock, deterministic for a seed);
# ssl::sim_hal (sim/hal) puts it behind the HAL interfaces (DroneCAN nodes on a virtual bus, a
# camera). Reading its files and pacing it against real time is the application's job
# (app/sim_io, ssl::sim_io).
add_library(ssl_sim
  src/random.cpp
  src/vehicle_params.cpp
  src/vehicle_model.cpp
  src/water_current.cpp
  src/sensors.cpp
  src/target_track.cpp
  src/sim_camera.cpp
  src/sim_world.cpp
  src/vehicle_errors.cpp
)
add_library(ssl::sim ALIAS ssl_sim)
target_include_directories(ssl_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ssl_sim PUBLIC ssl::render ssl::target ssl::geometry ssl::base Eigen3::Eigen
  PRIVATE ssl::warnings)

add_subdirectory(hal)

# sim/ depends on core/ and hal/ only (and Eigen): every target under sim/ is checked once the
# whole project is defined, so an edge to app/ or drivers/ fails the configure step.
function(ssl_check_sim_links dir)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(libs ${t} LINK_LIBRARIES)
    if(NOT libs)
      continue()
    endif()
    foreach(lib ${libs})
      if(lib STREQUAL "Eigen3::Eigen" OR lib STREQUAL "ssl::warnings")
        continue()
      endif()
      set(where "not a target")
      if(TARGET ${lib})
        get_target_property(real ${lib} ALIASED_TARGET)
        if(NOT real)
          set(real ${lib})
        endif()
        get_target_property(where ${real} SOURCE_DIR)
        file(RELATIVE_PATH where ${PROJECT_SOURCE_DIR} ${where})
        if(where MATCHES "^(core|hal|sim)(/|$)")
          continue()
        endif()
      endif()
      message(FATAL_ERROR "${t} links ${lib} (${where}): sim/ may link only core/, hal/ and Eigen")
    endforeach()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub ${subdirs})
    ssl_check_sim_links(${sub})
  endforeach()
endfunction()
# (The arguments of a deferred call are evaluated when it runs, at the top level.)
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL ssl_check_sim_links
  ${PROJECT_SOURCE_DIR}/sim)
