slsdem_add_test(validation_dynamics_hard_cases SOURCES test_hard_cases.c ${SLSDEM_DEM_KERNEL}
  LABELS validation TIMEOUT 300)
