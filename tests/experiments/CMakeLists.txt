find_package(ZLIB REQUIRED)  # pathplan_image_test inflates the PNG it writes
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
add_test(NAME cli_learn_projections_ceres_exact_pitch_smoke
         COMMAND vfa_cli learn-projections aircraft --samples 300 --set test_samples=100
                 --set fitter=ceres-lm --set hidden=6 --set epochs=5 --set exact_pitch_update=true
                 --set rollout_episodes=2 --set save_data=false --out ${CMAKE_CURRENT_BINARY_DIR}/lp_ceres)
set_tests_properties(cli_learn_projections_ceres_exact_pitch_smoke PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "fitter ceres-lm, exact pitch update.*landing agreement: ")
add_test(NAME cli_learn_projections_rejects_bad_fitter
         COMMAND vfa_cli learn-projections aircraft --set fitter=newton --out ${CMAKE_CURRENT_BINARY_DIR}/lp_bad_fitter)
set_tests_properties(cli_learn_projections_rejects_bad_fitter PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "fitter is 'newton': MakeTrainer\\(\\): unknown trainer")
add_test(NAME cli_learn_projections_rejects_bad_samples
         COMMAND vfa_cli learn-projections aircraft --samples 0 --out ${CMAKE_CURRENT_BINARY_DIR}/lp_bad)
set_tests_properties(cli_learn_projections_rejects_bad_samples PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "samples is 0, expected >= 1")
add_test(NAME cli_compare_fitters_smoke
         COMMAND vfa_cli compare-fitters --set train_points=200 --set test_points=100
                 --set neurons=10 --set fitters=irprop+,ceres-lm:cgnr,ceres-dogleg:dense-qr
                 --set rprop_epochs=20 --set ceres_iterations=3
                 --out ${CMAKE_CURRENT_BINARY_DIR}/compare_fitters)
set_tests_properties(cli_compare_fitters_smoke PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "ceres-dogleg:dense-qr.*wrote .*results.json")
add_test(NAME cli_compare_fitters_rejects_unknown_fitter
         COMMAND vfa_cli compare-fitters --set fitters=irprop+,adam
                 --out ${CMAKE_CURRENT_BINARY_DIR}/compare_fitters_bad)
set_tests_properties(cli_compare_fitters_rejects_unknown_fitter PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "unknown trainer 'adam'")
add_test(NAME cli_compare_fitters_runs_sequences
         COMMAND vfa_cli compare-fitters --set train_points=200 --set test_points=100
                 --set neurons=10 "--set" "fitters=irprop+@5>lm@2,rprop-lm"
                 --out ${CMAKE_CURRENT_BINARY_DIR}/compare_fitters_sequences)
set_tests_properties(cli_compare_fitters_runs_sequences PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "irprop\\+@5>lm@2 +0\\.[0-9]+.*rprop-lm +0\\.[0-9]+.*wrote .*results.json")
vfa_add_test(patterns_csv_test DEPS vfa_experiments LABEL unit)
add_test(NAME cli_compare_fitters_patterns_needs_file
         COMMAND vfa_cli compare-fitters --set problem=patterns
                 --out ${CMAKE_CURRENT_BINARY_DIR}/compare_fitters_bad)
set_tests_properties(cli_compare_fitters_patterns_needs_file PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "problem=patterns needs patterns_file")
vfa_add_test(compare_argmax_test DEPS vfa_experiments LABEL unit)
add_test(NAME cli_compare_argmax_needs_load
         COMMAND vfa_cli compare-argmax --out ${CMAKE_CURRENT_BINARY_DIR}/compare_argmax_bad)
set_tests_properties(cli_compare_argmax_needs_load PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "--load DIR is required")
add_test(NAME cli_compare_argmax_rejects_unknown_maximizer
         COMMAND vfa_cli compare-argmax --load . --set maximizers=grid-40,newton
                 --out ${CMAKE_CURRENT_BINARY_DIR}/compare_argmax_bad)
set_tests_properties(cli_compare_argmax_rejects_unknown_maximizer PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "maximizers: MakeActionMaximizer\\(\\).*newton")
vfa_add_test(ablation_test DEPS vfa_experiments LABEL unit)
add_test(NAME cli_ablate_sweep_resume_shard_merge
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/ablate_cli_test.sh $<TARGET_FILE:vfa_cli>
                 ${CMAKE_CURRENT_BINARY_DIR}/ablate)
set_tests_properties(cli_ablate_sweep_resume_shard_merge PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "ablate CLI checks passed")
add_test(NAME cli_ablate_rejects_unknown_key_before_running
         COMMAND vfa_cli ablate demo --grid no_such_key=1,2 --out ${CMAKE_CURRENT_BINARY_DIR}/ablate_bad)
set_tests_properties(cli_ablate_rejects_unknown_key_before_running PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "combination no_such_key=1 is not a valid demo config: .*unknown key 'no_such_key'")
vfa_add_test(pathplan_image_test DEPS vfa_experiments ZLIB::ZLIB LABEL unit)
vfa_add_test(pathplan_test DEPS vfa_experiments LABEL unit)
vfa_add_test(pathplan_v1_labels_test DEPS vfa_experiments LABEL unit)
add_test(NAME cli_pathplan_smoke
         COMMAND vfa_cli pathplan --trials 8 --seed 3 --set v1.start_states=300 --set v1.rollouts=2
                 --set v1.epochs=40 --set v1.rounds=1 --set traces=1 --set gif_frames=5
                 --out ${CMAKE_CURRENT_BINARY_DIR}/pathplan)
set_tests_properties(cli_pathplan_smoke PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "dynamic obstacles .*value-function.*wrote .*results.json, config.json, trials.csv, v1.txt")
add_test(NAME cli_pathplan_load_smoke
         COMMAND vfa_cli pathplan --trials 4 --obstacles static --set baselines=none
                 --load ${CMAKE_CURRENT_BINARY_DIR}/pathplan --out ${CMAKE_CURRENT_BINARY_DIR}/pathplan_load)
set_tests_properties(cli_pathplan_load_smoke PROPERTIES LABELS smoke DEPENDS cli_pathplan_smoke
                     PASS_REGULAR_EXPRESSION "static obstacles .*value-function")
add_test(NAME cli_pathplan_greedy_smoke
         COMMAND vfa_cli pathplan --trials 4 --obstacles static --set baselines=none --set traces=0
                 --set v1.labels=greedy --set v1.iterations=1 --set v1.start_states=300
                 --set v1.rollouts=2 --set v1.epochs=40 --set v1.rounds=1 --set v1.refit_epochs=40
                 --set v1.refit_rounds=1 --set v1.room_episodes=5 --set planner.depth=1
                 --out ${CMAKE_CURRENT_BINARY_DIR}/pathplan_greedy)
set_tests_properties(cli_pathplan_greedy_smoke PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "static obstacles .*value-function")
add_test(NAME cli_pathplan_rejects_bad_motion
         COMMAND vfa_cli pathplan --set room.obstacle_motion=wander --out ${CMAKE_CURRENT_BINARY_DIR}/pathplan_bad)
set_tests_properties(cli_pathplan_rejects_bad_motion PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "obstacle_motion is 'wander'")
add_test(NAME cli_pathplan_rejects_bad_mode
         COMMAND vfa_cli pathplan --obstacles some --out ${CMAKE_CURRENT_BINARY_DIR}/pathplan_bad)
set_tests_properties(cli_pathplan_rejects_bad_mode PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "obstacles is 'some'")
add_test(NAME cli_pathplan_rejects_bad_prediction
         COMMAND vfa_cli pathplan --set planner.prediction=psychic --out ${CMAKE_CURRENT_BINARY_DIR}/pathplan_bad)
set_tests_properties(cli_pathplan_rejects_bad_prediction PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "prediction is 'psychic'")

# vfa autoland (docs/autoland.md).
vfa_add_test(autoland_experiment_test DEPS vfa_experiments LABEL smoke)
vfa_add_test(autoland_draws_test DEPS vfa_experiments LABEL smoke)
# method=q-learning (docs/q_learning.md).
vfa_add_test(autoland_qlearning_test DEPS vfa_experiments LABEL smoke)
add_test(NAME cli_autoland_qlearning_smoke
         COMMAND vfa_cli autoland --set method=q-learning --set qlearning.bins=4
                 --set qlearning.episodes=500 --runs 4 --set threads=2
                 --out ${CMAKE_CURRENT_BINARY_DIR}/autoland_qlearning)
set_tests_properties(cli_autoland_qlearning_smoke PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "tabular Q-learning .*q-learning +[0-9]+ / 4 .*learning: 500 episodes.*reference .*wrote .*learning.csv")
add_test(NAME cli_autoland_qlearning_rejects_bad_value
         COMMAND vfa_cli autoland --set method=q-learning --set qlearning.alpha_schedule=adam)
set_tests_properties(cli_autoland_qlearning_rejects_bad_value PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "qlearning.alpha_schedule is 'adam'")
add_test(NAME cli_ablate_autoland_qlearning_bins
         COMMAND sh -c "rm -rf \"$1\" && \"$0\" ablate autoland --grid qlearning.bins=3,4 \
                 --set method=q-learning --set qlearning.episodes=300 --set baselines=false \
                 --runs 4 --jobs 2 --out \"$1\" && cat \"$1/ablation.csv\""
                 $<TARGET_FILE:vfa_cli> ${CMAKE_CURRENT_BINARY_DIR}/ablate_qlearning)
set_tests_properties(cli_ablate_autoland_qlearning_bins PROPERTIES LABELS smoke
                     PASS_REGULAR_EXPRESSION "qlearning.bins.*\n3,.*\n4,")
vfa_add_test(autoland_exploration_test DEPS vfa_experiments LABEL smoke)
vfa_add_test(autoland_combined_test DEPS vfa_experiments LABEL smoke)
add_test(NAME cli_autoland_smoke
         COMMAND vfa_cli autoland --runs 6 --set projections.samples=400 --set projections.test_samples=100
                 --set projections.epochs=20 --set projections.rollout_episodes=2 --set trajectories=100
                 --set max_patterns=300 --set neurons=30 --set epochs=20 --set rounds=1 --set threads=2
                 --set combined_rounds=1 --set combined_episodes=8 --set draw_runs=8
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
vfa_add_test(autoland_greedy_test DEPS vfa_experiments LABEL unit)
vfa_add_test(autoland_model_error_test DEPS vfa_experiments LABEL unit)
vfa_add_test(autoland_value_function_test DEPS vfa_experiments LABEL unit)
