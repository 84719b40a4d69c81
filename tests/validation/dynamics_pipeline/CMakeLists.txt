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
