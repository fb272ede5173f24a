# Warnings for vfa's own code only (never exported to consumers).
function(vfa_set_warnings target)
  target_compile_options(${target} PRIVATE $<BUILD_INTERFACE:-Wall -Wextra -Wpedantic -Wshadow
                                           -Wnon-virtual-dtor>)
  # GCC 12 reports false positives inside its own AVX-512 intrinsics when Eigen's packet math
  # is inlined with -march=native on AVX-512 hosts (uninitialised masks, and 512-bit loads on
  # small fixed-size vectors in size-guarded dead branches).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE
                           $<BUILD_INTERFACE:-Wno-maybe-uninitialized -Wno-array-bounds>)
  endif()
  if(VFA_WERROR)
    target_compile_options(${target} PRIVATE $<BUILD_INTERFACE:-Werror>)
  endif()
endfunction()

# Code generation flags shared by every vfa target (not exported: consumers choose their own).
function(vfa_set_codegen target)
  if(VFA_NATIVE)
    target_compile_options(${target} PRIVATE $<BUILD_INTERFACE:-march=native -mprefer-vector-width=512>)
  endif()
  if(VFA_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-sanitize-recover=all
                                             -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# A vfa library: vfa_<name>, alias vfa::<name>, headers in <dir>/include, sources given.
function(vfa_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(vfa_${name} ${ARG_SOURCES})
  add_library(vfa::${name} ALIAS vfa_${name})
  target_compile_features(vfa_${name} PUBLIC cxx_std_17)
  target_include_directories(vfa_${name} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(vfa_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(vfa_${name} PROPERTIES EXPORT_NAME ${name} VERSION ${PROJECT_VERSION}
                                               SOVERSION ${PROJECT_VERSION_MAJOR})
  vfa_set_warnings(vfa_${name})
  vfa_set_codegen(vfa_${name})
  install(TARGETS vfa_${name} EXPORT vfaTargets
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# A GoogleTest executable tests/<dir>/<name>.cc with a ctest label.
function(vfa_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;DEPS" ${ARGN})
  if(NOT ARG_SOURCES)
    set(ARG_SOURCES ${name}.cc)
  endif()
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} vfa_testing GTest::gmock GTest::gtest_main)
  vfa_set_warnings(${name})
  vfa_set_codegen(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} DISCOVERY_TIMEOUT 60)
endfunction()

# A Google Benchmark executable benchmarks/<name>.cc.
function(vfa_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  add_executable(${name} ${name}.cc)
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE NDEBUG)
  vfa_set_warnings(${name})
  vfa_set_codegen(${name})
endfunction()
