vfa_add_library(dynamics
  SOURCES
    src/dynamics.cc
  PUBLIC_DEPS vfa_core)
