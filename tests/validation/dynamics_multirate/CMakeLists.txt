set(COMMON ${CMAKE_SOURCE_DIR}/tests/validation/dynamics_common)
slsdem_add_test(validation_dynamics_multirate SOURCES test_multirate.c ${COMMON}/pour.c
  ${SLSDEM_DEM_KERNEL} LABELS "validation" TIMEOUT 600)
