# drivers/: the Linux implementations of the hal/ interfaces. One library per driver folder;
# ssl::drivers links them all for the application.
add_subdirectory(common)
add_subdirectory(socketcan)
add_subdirectory(gpiod)
add_subdirectory(v4l2)

add_library(ssl_drivers INTERFACE)
add_library(ssl::drivers ALIAS ssl_drivers)
target_link_libraries(ssl_drivers INTERFACE ssl::socketcan ssl::gpiod ssl::v4l2)
