vfa_add_library(core
  SOURCES
    src/atomic_file.cc
    src/least_squares_objective.cc
    src/rbf_fit_objective.cc
    src/rbf_fitter.cc
    src/rbf_network.cc
    src/rbf_network_io.cc
    src/structure_adaptation.cc
    src/text_format.cc
    src/trainer.cc
    src/types.cc
  PUBLIC_DEPS Eigen3::Eigen)

configure_file(include/vfa/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/vfa/version.h @ONLY)
target_include_directories(vfa_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/vfa/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vfa)
