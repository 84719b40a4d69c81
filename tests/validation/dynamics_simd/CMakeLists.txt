slsdem_add_test(validation_dynamics_simd SOURCES test_simd.c ${SLSDEM_DEM_KERNEL}
  LIBRARIES ${SLSDEM_OPENMP_LIBS} LABELS validation TIMEOUT 300)
