find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers (gradient checks, test problems), header-only.
add_library(vfa_testing INTERFACE)
target_include_directories(vfa_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vfa_testing INTERFACE vfa_core)

add_subdirectory(libvfa)
add_subdirectory(solvers)
if(VFA_BUILD_EXPERIMENTS)
  add_subdirectory(experiments)
endif()
add_subdirectory(dynamics)
