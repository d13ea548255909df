# core/: pure libraries. Standard library and Eigen only: no OS headers, no I/O, no threads.
add_subdirectory(base)
add_subdirectory(target)
add_subdirectory(detect)
add_subdirectory(render)
add_subdirectory(geometry)
add_subdirectory(rt)
add_subdirectory(control)
add_subdirectory(tracking)
