slsdem_add_test(validation_dynamics_energy SOURCES test_energy.c ${SLSDEM_DEM_KERNEL}
  LABELS validation TIMEOUT 200)
