vfa_add_test(demo_test DEPS vfa_experiments LABEL smoke)

# The CLI's contract: a bad option exits 2 with a message, --dump-config prints the config.
add_test(NAME cli_rejects_unknown_key COMMAND vfa_cli demo --set no_such_key=1)
set_tests_properties(cli_rejects_unknown_key PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "unknown key 'no_such_key'")
add_test(NAME cli_rejects_bad_value COMMAND vfa_cli demo --set rounds=0)
set_tests_properties(cli_rejects_bad_value PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "rounds must be >= 1")
add_test(NAME cli_dump_config COMMAND vfa_cli demo --dump-config --set neurons=7)
set_tests_properties(cli_dump_config PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "\"neurons\": 7")
add_test(NAME cli_simulate_rejects_unknown_controller
         COMMAND vfa_cli simulate aircraft --controller pilot --out ${CMAKE_CURRENT_BINARY_DIR}/sim_bad)
set_tests_properties(cli_simulate_rejects_unknown_controller PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "controller is 'pilot'")
add_test(NAME cli_simulate_writes_results
         COMMAND vfa_cli simulate aircraft --runs 5 --traces 1 --out ${CMAKE_CURRENT_BINARY_DIR}/sim)
set_tests_properties(cli_simulate_writes_results PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "wrote .*results.json, config.json and 1 episode CSV")
vfa_add_test(simulate_config_test DEPS vfa_experiments LABEL unit)
add_test(NAME cli_simulate_aircraft_set_nested_key
         COMMAND vfa_cli simulate aircraft --dump-config --set reference.flare_time_constant=10
                 --integrator cvode)
set_tests_properties(cli_simulate_aircraft_set_nested_key PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "\"aircraft.integrator\": \"cvode\".*\"reference.flare_time_constant\": 10")
add_test(NAME cli_simulate_room_writes_results
         COMMAND vfa_cli simulate room --policy exploration --obstacles both --trials 20 --seed 3
                 --out ${CMAKE_CURRENT_BINARY_DIR}/sim_room)
set_tests_properties(cli_simulate_room_writes_results PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "dynamic obstacles: exploration: success rate.*wrote .*results.json, config.json, trials.csv")
add_test(NAME cli_simulate_room_rejects_bad_mode
         COMMAND vfa_cli simulate room --obstacles some --out ${CMAKE_CURRENT_BINARY_DIR}/sim_room_bad)
set_tests_properties(cli_simulate_room_rejects_bad_mode PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "obstacles is 'some'")
add_test(NAME cli_learn_projections_smoke
         COMMAND vfa_cli learn-projections aircraft --samples 300 --set test_samples=100
                 --set epochs=20 --set rollout_episodes=3 --out ${CMAKE_CURRENT_BINARY_DIR}/lp)
set_tests_properties(cli_learn_projections_smoke PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "landing agreement: .*wrote .*p_plus.txt,p_minus.txt,results.json")
add_test(NAME cli_learn_projections_rejects_bad_samples
         COMMAND vfa_cli learn-projections aircraft --samples 0 --out ${CMAKE_CURRENT_BINARY_DIR}/lp_bad)
set_tests_properties(cli_learn_projections_rejects_bad_samples PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "samples is 0, expected >= 1")

# vfa autoland (docs/autoland.md).
vfa_add_test(autoland_experiment_test DEPS vfa_experiments LABEL smoke)
add_test(NAME cli_autoland_smoke
         COMMAND vfa_cli autoland --runs 6 --set projections.samples=400 --set projections.test_samples=100
                 --set projections.epochs=20 --set projections.rollout_episodes=2 --set trajectories=100
                 --set max_patterns=300 --set neurons=30 --set epochs=20 --set rounds=1 --set threads=2
                 --out ${CMAKE_CURRENT_BINARY_DIR}/autoland)
set_tests_properties(cli_autoland_smoke PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "greedy .*paper: .*reference .*wrote .*results.json")
add_test(NAME cli_autoland_rejects_unknown_key COMMAND vfa_cli autoland --set no_such_key=1)
set_tests_properties(cli_autoland_rejects_unknown_key PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "no_such_key")
add_test(NAME cli_autoland_rejects_bad_value COMMAND vfa_cli autoland --set projection=magic)
set_tests_properties(cli_autoland_rejects_bad_value PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "projection is 'magic'")
add_test(NAME cli_autoland_dump_config COMMAND vfa_cli autoland --dump-config --set integrator=cvode)
set_tests_properties(cli_autoland_dump_config PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "\"argmax\": \"grid-40\".*\"fitter\": \"irprop\\+\".*\"integrator\": \"cvode\".*\"projection\": \"learned\"")
# --load through the CLI: the saved config is the base, --set overrides it.
add_test(NAME cli_autoland_load
         COMMAND vfa_cli autoland --load ${CMAKE_CURRENT_BINARY_DIR}/autoland --runs 3 --set baselines=false
                 --out ${CMAKE_CURRENT_BINARY_DIR}/autoland_load)
set_tests_properties(cli_autoland_load PROPERTIES LABELS smoke DEPENDS cli_autoland_smoke
                     PASS_REGULAR_EXPRESSION "loading .*value_function.txt.*greedy +[0-9]+ / 3 ")
