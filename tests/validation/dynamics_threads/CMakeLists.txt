slsdem_add_test(validation_dynamics_threads SOURCES test_threads.c ${SLSDEM_DEM_KERNEL}
  LIBRARIES ${SLSDEM_OPENMP_LIBS} LABELS validation TIMEOUT 300)
# The same comparison when the OpenMP runtime grants one thread where two are
# asked for: every thread's share must still be computed.
add_test(NAME validation_dynamics_threads_granted_fewer COMMAND validation_dynamics_threads)
set_tests_properties(validation_dynamics_threads_granted_fewer PROPERTIES
  ENVIRONMENT "OMP_THREAD_LIMIT=1" LABELS validation TIMEOUT 300)
