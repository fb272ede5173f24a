# SUNDIALS (CVODE) is private to vfa_dynamics: no SUNDIALS header appears in a public header and
# only src/cvode_integrator.cc includes one.
find_package(SUNDIALS REQUIRED)

vfa_add_library(dynamics
  SOURCES
    src/aircraft_controllers.cc
    src/aircraft_dynamics.cc
    src/aircraft_model.cc
    src/autoland.cc
    src/autoland_episodes.cc
    src/cvode_integrator.cc
    src/lift_curve.cc
    src/room.cc
  PUBLIC_DEPS vfa_core
  PRIVATE_DEPS SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
               SUNDIALS::sunlinsoldense)
