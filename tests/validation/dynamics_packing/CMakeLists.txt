set(COMMON ${CMAKE_SOURCE_DIR}/tests/validation/dynamics_common)
# The longest test under the sanitizers (~60 s on a 2-core machine). It was once kept out of
# the sanitized run for LeakSanitizer's tracer crash at exit; that is the dynamic TLS misreading
# that intercept_tls_get_addr=0 in SLSDEM_TEST_ENV (tests/CMakeLists.txt) avoids.
slsdem_add_test(validation_dynamics_packing SOURCES test_packing.c ${COMMON}/pour.c ${SLSDEM_DEM_KERNEL}
  LABELS "validation" TIMEOUT 600)
