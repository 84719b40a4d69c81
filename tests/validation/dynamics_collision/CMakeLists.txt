slsdem_add_test(validation_dynamics_collision SOURCES test_collision.c ${SLSDEM_DEM_KERNEL}
  LABELS validation TIMEOUT 120)
