# End-to-end: slsdem run on small pipelines with the dynamics modules.
set(check ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.sh)
add_test(NAME validation_dynamics_pipeline_layer
  COMMAND sh ${check} $<TARGET_FILE:slsdem> ${SLSDEM_BUILD_MODULE_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/one_layer.yaml
          "dynamics.deposit.layers == 1" "dynamics.deposit.inserted > 100"
          "dynamics.dem.settled_count >= 1" "dynamics.dem.removed == 0"
          "dynamics.deposit.achieved_mean_diameter > 4.8e-5"
          "dynamics.deposit.achieved_mean_diameter < 5.2e-5"
          "dynamics.dem.census_samples >= 1" "dynamics.dem.census_gain_blocks >= 1"
          "dynamics.dem.census_gain_ideal >= 1" "dynamics.dem.census_level0_fraction <= 1"
          "neighbour_checks_skipped > 0" "neighbour_builds >= 2"
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
add_test(NAME validation_dynamics_pipeline_open_bottom
  COMMAND sh ${check} $<TARGET_FILE:slsdem> ${SLSDEM_BUILD_MODULE_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/open_bottom.yaml "dynamics.dem.removed == 20"
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
# Multi-rate steps: a restart from a checkpoint gives the bits of the run that wrote it.
add_test(NAME validation_dynamics_pipeline_multirate_restart
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/multirate_restart.sh $<TARGET_FILE:slsdem>
          ${SLSDEM_BUILD_MODULE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/one_layer.yaml
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(validation_dynamics_pipeline_layer validation_dynamics_pipeline_open_bottom
  validation_dynamics_pipeline_multirate_restart
  PROPERTIES LABELS "validation;pipeline" TIMEOUT 300 ENVIRONMENT "${SLSDEM_TEST_ENV}")
# The blade sweeps the whole domain; what it pushes out is counted; speeds stay of the order
# of the blade's (a grain hit by a rigid plate at v leaves at (1 + e) v = 1.5 m/s here).
add_test(NAME validation_dynamics_pipeline_blade
  COMMAND sh ${check} $<TARGET_FILE:slsdem> ${SLSDEM_BUILD_MODULE_DIR}
          ${CMAKE_CURRENT_SOURCE_DIR}/blade.yaml "dynamics.dem.blade_x >= 8.0e-4"
          "dynamics.dem.removed >= 1" "dynamics.dem.max_speed < 2.5"
          "dynamics.deposit.inserted == 60"
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(validation_dynamics_pipeline_blade
  PROPERTIES LABELS "validation;pipeline" TIMEOUT 300 ENVIRONMENT "${SLSDEM_TEST_ENV}")
# A skin too thin for the travel per sub-step is refused before anything is written, with
# the two ways out; the thinnest skin allowed runs.
set(expect ${PROJECT_SOURCE_DIR}/tests/abi/expect.sh)
set(refused_out ${CMAKE_CURRENT_BINARY_DIR}/skin_refused.h5)
add_test(NAME validation_dynamics_pipeline_skin_refused
  COMMAND sh ${expect} 1
          "one_layer.yaml:[0-9]+:[0-9]+: error: module dynamics.dem: setup failed"
          --also "displacement 0.02 x the smallest radius 2.5e-05 m = 5e-07 m, is not below half \\(5e-07 m\\) of the neighbour skin run.skin = 1e-06 m"
          --also "hint: set modules.dynamics.dem.displacement to less than 0.02 \\(now 0.02\\), or run.skin to more than 1e-06 m"
          --also "nothing was written" --absent ${refused_out}
          -- $<TARGET_FILE:slsdem> run ${CMAKE_CURRENT_SOURCE_DIR}/one_layer.yaml
          --module-path ${SLSDEM_BUILD_MODULE_DIR} --set run.skin=1.0e-6
          --set outputs.file=${refused_out})
add_test(NAME validation_dynamics_pipeline_skin_thin
  COMMAND sh ${expect} 0 "one_layer.yaml: done, t = 2e-05 s"
          --also "dynamics.dem.steps +[1-9][0-9]* " -- $<TARGET_FILE:slsdem> run
          ${CMAKE_CURRENT_SOURCE_DIR}/one_layer.yaml --module-path ${SLSDEM_BUILD_MODULE_DIR}
          --set run.skin=1.25e-6 --set run.end_time=2e-5)
set_tests_properties(validation_dynamics_pipeline_skin_refused validation_dynamics_pipeline_skin_thin
  PROPERTIES LABELS "validation;pipeline" TIMEOUT 60 ENVIRONMENT "${SLSDEM_TEST_ENV}")
