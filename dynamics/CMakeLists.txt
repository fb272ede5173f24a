# SUNDIALS (CVODE) is private to vfa_dynamics: no SUNDIALS header appears in a public header and
# only src/cvode_integrator.cc includes one.
find_package(SUNDIALS REQUIRED)
find_package(Threads REQUIRED)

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
    src/room_episodes.cc
    src/room_policies.cc
  PUBLIC_DEPS vfa_core
  PRIVATE_DEPS Threads::Threads SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense
               SUNDIALS::sunlinsoldense)
