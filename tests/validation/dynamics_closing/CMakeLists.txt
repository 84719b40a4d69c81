slsdem_add_test(validation_dynamics_closing SOURCES test_closing.c ${SLSDEM_DEM_KERNEL}
  LABELS validation)
