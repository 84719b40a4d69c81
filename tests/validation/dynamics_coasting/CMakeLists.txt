slsdem_add_test(validation_dynamics_coasting SOURCES test_coasting.c ${SLSDEM_DEM_KERNEL}
  LIBRARIES ${SLSDEM_OPENMP_LIBS} LABELS validation TIMEOUT 600)
