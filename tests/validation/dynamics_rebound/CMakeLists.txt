# Restitution of dynamics.dem measured through `slsdem run` / `slsdem study` by
# diagnostics.rebound (check_rebound.sh gives the closed forms and tolerances).
foreach(mode elastic study)
  add_test(NAME validation_dynamics_rebound_${mode}
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_rebound.sh $<TARGET_FILE:slsdem> ${mode})
  set_tests_properties(validation_dynamics_rebound_${mode} PROPERTIES LABELS "validation;pipeline"
    TIMEOUT 120 ENVIRONMENT "${SLSDEM_TEST_ENV}")
endforeach()
