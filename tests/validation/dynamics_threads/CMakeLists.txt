set(DEM ${CMAKE_SOURCE_DIR}/modules/dynamics/dem)
set(libs)
if(OpenMP_C_FOUND)
  set(libs OpenMP::OpenMP_C)
endif()
slsdem_add_test(validation_dynamics_threads SOURCES test_threads.c
  ${CMAKE_SOURCE_DIR}/tests/validation/dynamics_common/dem_harness.c ${DEM}/contact.c ${DEM}/dem_system.c
  LIBRARIES ${libs} LABELS validation TIMEOUT 300)
# The same comparison when the OpenMP runtime grants one thread where two are
# asked for: every thread's share must still be computed.
add_test(NAME validation_dynamics_threads_granted_fewer COMMAND validation_dynamics_threads)
set_tests_properties(validation_dynamics_threads_granted_fewer PROPERTIES
  ENVIRONMENT "OMP_THREAD_LIMIT=1" LABELS validation TIMEOUT 300)
