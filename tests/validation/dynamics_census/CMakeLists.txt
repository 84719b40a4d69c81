set(DEM ${CMAKE_SOURCE_DIR}/modules/dynamics/dem)
slsdem_add_test(validation_dynamics_census SOURCES test_census.c
  ${SLSDEM_DEM_KERNEL} ${DEM}/step_census.c LIBRARIES ${SLSDEM_OPENMP_LIBS} LABELS validation)
