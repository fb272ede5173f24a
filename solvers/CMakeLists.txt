# Ceres is private to vfa_solvers: no Ceres header appears in a public header and only
# src/ceres_trainer.cc includes one.
find_package(Ceres 2.1 REQUIRED)

vfa_add_library(solvers
  SOURCES
    src/ceres_trainer.cc
    src/make_trainer.cc
    src/rprop_trainer.cc
  PUBLIC_DEPS vfa_core
  PRIVATE_DEPS Ceres::ceres)
