# ssl::detect (namespace ssl::detect): the self-similar landmark detector: the matching kernels
# (per ISA, and the naive reference), peaks, radius estimation, verification and roles.
add_library(ssl_detect
  peaks.cpp
  radius_estimator.cpp
  role_assigner.cpp
  detector.cpp
  padded_frame.cpp
  match_kernel.cpp
  match_reference.cpp
  kernel_isa_generic.cpp
  kernel_isa_avx2.cpp
  kernel_isa_avx512.cpp
)
add_library(ssl::detect ALIAS ssl_detect)
target_include_directories(ssl_detect PUBLIC ${PROJECT_SOURCE_DIR}/core)
target_link_libraries(ssl_detect PUBLIC ssl::target ssl::base Eigen3::Eigen PRIVATE ssl::warnings)
# Per-ISA builds of the same row kernels; match_kernel.cpp dispatches at run time. Only these
# two files get the extra -m flags, so nothing else can emit AVX by accident.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  set_source_files_properties(kernel_isa_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  set_source_files_properties(kernel_isa_avx512.cpp PROPERTIES
    COMPILE_OPTIONS "-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-mfma;-mavx2")
endif()
# Vector-extension types wider than the baseline ABI only ever live inside these files.
target_compile_options(ssl_detect PRIVATE -Wno-psabi)
