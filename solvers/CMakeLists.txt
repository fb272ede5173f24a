# Ceres and NLopt are private to vfa_solvers: no Ceres or NLopt header appears in a public
# header; only src/ceres_trainer.cc includes Ceres and only src/nlopt_action_maximizer.cc NLopt.
# Debian's libnlopt-dev (a dependency of libnlopt-cxx-dev) provides the CMake package NLopt with
# the imported target NLopt::nlopt.
find_package(Ceres 2.1 REQUIRED)
find_package(NLopt REQUIRED)

vfa_add_library(solvers
  SOURCES
    src/candidate_set_maximizer.cc
    src/ceres_trainer.cc
    src/levenberg_marquardt_trainer.cc
    src/make_action_maximizer.cc
    src/make_trainer.cc
    src/nlopt_action_maximizer.cc
    src/rprop_trainer.cc
    src/sequence_trainer.cc
  PUBLIC_DEPS vfa_core
  PRIVATE_DEPS Ceres::ceres NLopt::nlopt)
