find_package(benchmark REQUIRED)

vfa_add_benchmark(rbf_network_benchmark DEPS vfa_core vfa_solvers)
vfa_add_benchmark(dynamics_benchmark DEPS vfa_dynamics)
vfa_add_benchmark(trainer_benchmark DEPS vfa_core vfa_solvers)
vfa_add_benchmark(mlp_benchmark DEPS vfa_core)
