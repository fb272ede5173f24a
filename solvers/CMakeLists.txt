vfa_add_library(solvers
  SOURCES
    src/rprop_trainer.cc
  PUBLIC_DEPS vfa_core)
