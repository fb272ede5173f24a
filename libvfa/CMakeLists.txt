find_package(Threads REQUIRED)
vfa_add_library(core
  SOURCES
    src/action_maximizer.cc
    src/atomic_file.cc
    src/backward_exploration.cc
    src/dynamics.cc
    src/forward_exploration.cc
    src/learned_projection.cc
    src/least_squares_objective.cc
    src/mlp.cc
    src/mlp_fit_objective.cc
    src/mlp_io.cc
    src/pattern_value_iteration.cc
    src/projection_ensemble.cc
    src/refined_inverse.cc
    src/projection_network.cc
    src/held_action_dynamics.cc
    src/local_rbf_network.cc
    src/q_learning.cc
    src/projected_value.cc
    src/random.cc
    src/rbf_fit_objective.cc
    src/rbf_fitter.cc
    src/rbf_network.cc
    src/rbf_network_io.cc
    src/statistics.cc
    src/structure_adaptation.cc
    src/text_format.cc
    src/trainer.cc
    src/transition_dataset.cc
    src/types.cc
    src/uniform_grid.cc
    src/value_reading.cc
  PUBLIC_DEPS Eigen3::Eigen Threads::Threads)

configure_file(include/vfa/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/vfa/version.h @ONLY)
target_include_directories(vfa_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/vfa/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/vfa)

# Eigen objects cross vfa's library boundary (returned by value, freed by the caller). Eigen's
# heap allocator depends on the SIMD flags of each translation unit: under AVX or AVX-512 it
# over-allocates and offsets the pointer, under SSE2 it calls malloc directly, so a vector
# allocated inside a -march=native libvfa and freed by a portable program corrupts the heap.
# Two settings, exported so consumers compile with them too:
# - EIGEN_MALLOC_ALREADY_ALIGNED=0: every translation unit uses Eigen's own aligned allocator,
#   which stores the original pointer next to the block, so any unit frees any unit's block
#   whatever alignment it asked for. (=1, plain malloc everywhere, looked simpler but is wrong:
#   Eigen's matrix-product kernels still assume their work buffers have the ISA's 32/64-byte
#   alignment and crash under AVX; found by the MLP, tests/libvfa/eigen_abi_test.cc.)
# - EIGEN_MAX_ALIGN_BYTES=16: objects are only assumed 16-byte aligned, since a block allocated
#   by a portable unit is; Eigen then uses unaligned packet loads on heap data, which cost the
#   same as aligned ones on AVX2/AVX-512 hardware.
target_compile_definitions(vfa_core PUBLIC EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=0)

# See rbf_kernel.h and backup_kernel.h: contraction is explicit in the kernels, so evaluation and
# value iteration are bit-reproducible whatever the alignment of the neuron arrays.
set_source_files_properties(src/rbf_network.cc src/pattern_value_iteration.cc PROPERTIES
                            COMPILE_OPTIONS -ffp-contract=off)
