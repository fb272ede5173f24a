find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)  # PNG output of vfa pathplan (Debian zlib1g-dev)

# Shared experiment plumbing: config archives, output directories, results and plots.
add_library(vfa_experiments_common STATIC
  common/aircraft_config.cc
  common/config_archive.cc
  common/output.cc
  common/patterns_csv.cc
  common/process.cc
  common/progress.cc
  common/room_config.cc
  common/split.cc
  common/svg_plot.cc
  common/targets.cc)
target_include_directories(vfa_experiments_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vfa_experiments_common PUBLIC vfa_core vfa_dynamics nlohmann_json::nlohmann_json)
set_target_properties(vfa_experiments_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
vfa_set_warnings(vfa_experiments_common)
vfa_set_codegen(vfa_experiments_common)

# The experiments themselves, as a library so tests can run them without the CLI.
add_library(vfa_experiments STATIC
  ablate/ablation.cc
  autoland/autoland.cc
  autoland/autoland_config.cc
  autoland/autoland_draws.cc
  autoland/autoland_projections.cc
  autoland/autoland_exploration.cc
  autoland/autoland_evaluation.cc
  autoland/autoland_model_error.cc
  autoland/autoland_qlearning.cc
  autoland/autoland_report.cc
  autoland/autoland_value_function.cc
  compare_argmax/compare_argmax.cc
  compare_fitters/compare_fitters.cc
  demo/demo.cc
  pathplan/pathplan.cc
  pathplan/pathplan_figures.cc
  pathplan/pathplan_trials.cc
  pathplan/planner_policy.cc
  pathplan/raster_image.cc
  pathplan/v1_room_labels.cc
  pathplan/v1_training.cc
  projections/learn_projections.cc
  simulate/simulate_config.cc)
target_link_libraries(vfa_experiments PUBLIC vfa_experiments_common vfa_core vfa_solvers vfa_dynamics)
target_link_libraries(vfa_experiments PRIVATE ZLIB::ZLIB)
set_target_properties(vfa_experiments PROPERTIES POSITION_INDEPENDENT_CODE ON)
vfa_set_warnings(vfa_experiments)
vfa_set_codegen(vfa_experiments)

add_executable(vfa_cli
  vfa_main.cc
  ablate/ablate_command.cc
  autoland/autoland_command.cc
  compare_argmax/compare_argmax_command.cc
  compare_fitters/compare_fitters_command.cc
  demo/demo_command.cc
  pathplan/pathplan_command.cc
  simulate/simulate_command.cc
  projections/learn_projections_command.cc)
target_link_libraries(vfa_cli PRIVATE vfa_experiments CLI11::CLI11)
set_target_properties(vfa_cli PROPERTIES OUTPUT_NAME vfa)
vfa_set_warnings(vfa_cli)
vfa_set_codegen(vfa_cli)
install(TARGETS vfa_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
