vfa_add_test(aircraft_dynamics_test DEPS vfa_dynamics LABEL unit)
vfa_add_test(autoland_test DEPS vfa_dynamics LABEL unit)
vfa_add_test(room_test DEPS vfa_dynamics LABEL unit)
vfa_add_test(euler_vs_cvode_test DEPS vfa_dynamics LABEL unit)
