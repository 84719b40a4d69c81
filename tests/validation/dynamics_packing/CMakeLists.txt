set(COMMON ${CMAKE_SOURCE_DIR}/tests/validation/dynamics_common)
# Label no-sanitize: under ASan+UBSan the test is clean (detect_leaks=0), but LeakSanitizer's
# tracer crashes at exit while reading this process's dynamic TLS ("Tracer caught signal 11",
# DTLS entry at 0x15a); with LSAN_OPTIONS=use_tls=0 it only lists blocks that glib and dlerror
# keep in TLS. It also takes ~80 s under the sanitizers on a loaded 2-core machine.
slsdem_add_test(validation_dynamics_packing SOURCES test_packing.c ${COMMON}/pour.c ${SLSDEM_DEM_KERNEL}
  LABELS "validation;no-sanitize" TIMEOUT 600)
