# NLopt is private to vfa_solvers: no NLopt header appears in a public header and only
# src/nlopt_action_maximizer.cc includes one. Debian's libnlopt-dev (a dependency of
# libnlopt-cxx-dev) provides the CMake package NLopt with the imported target NLopt::nlopt.
find_package(NLopt REQUIRED)

vfa_add_library(solvers
  SOURCES
    src/candidate_set_maximizer.cc
    src/make_action_maximizer.cc
    src/nlopt_action_maximizer.cc
    src/rprop_trainer.cc
  PUBLIC_DEPS vfa_core
  PRIVATE_DEPS NLopt::nlopt)
