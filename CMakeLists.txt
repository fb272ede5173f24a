cmake_minimum_required(VERSION 3.22)
project(vfa VERSION 0.1.0 LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(FeatureSummary)

option(VFA_BUILD_TESTS "Build the GoogleTest suites under tests/" ON)
option(VFA_BUILD_BENCHMARKS "Build the Google Benchmark programs under benchmarks/" ON)
option(VFA_BUILD_EXPERIMENTS "Build the experiments CLI (build/bin/vfa)" ON)
option(VFA_NATIVE "Tune the build to this machine (-march=native); OFF gives a portable build" ON)
option(VFA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VFA_WERROR "Treat warnings as errors (CI)" OFF)
option(BUILD_SHARED_LIBS "Build vfa as shared libraries" ON)

add_feature_info(VFA_NATIVE VFA_NATIVE "-march=native code generation")
add_feature_info(VFA_SANITIZE VFA_SANITIZE "ASan + UBSan instrumentation")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
# Installed programs find the installed libraries relative to themselves (relocatable install).
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_CXX_VISIBILITY_PRESET default)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(VfaHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(libvfa)
add_subdirectory(dynamics)
add_subdirectory(solvers)

# The umbrella target outside programs link: vfa::vfa.
add_library(vfa_all INTERFACE)
add_library(vfa::vfa ALIAS vfa_all)
target_link_libraries(vfa_all INTERFACE vfa_core vfa_dynamics vfa_solvers)
set_target_properties(vfa_all PROPERTIES EXPORT_NAME vfa)
install(TARGETS vfa_all EXPORT vfaTargets)

if(VFA_BUILD_EXPERIMENTS)
  add_subdirectory(experiments)
endif()
if(VFA_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(VFA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(EXPORT vfaTargets
        NAMESPACE vfa::
        FILE vfaTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vfa)
configure_package_config_file(cmake/vfaConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/vfaConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vfa)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vfaConfigVersion.cmake
                                 COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vfaConfig.cmake ${PROJECT_BINARY_DIR}/vfaConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/vfa)

feature_summary(WHAT ENABLED_FEATURES DISABLED_FEATURES)
