# Each test folder (tests/<kind>/<name>/ or tests/<kind>/) has its own CMakeLists.txt.
# Tests find the build's modules through SLSDEM_MODULE_PATH.
# intercept_tls_get_addr=0: the sanitizer runtime of clang 14 (as of LLVM 16) takes a dynamic
# TLS block whose address falls 16 bytes into a page for one with a pre-2.25 glibc header and
# reads a bogus range from the two words before it; LeakSanitizer's tracer then dies at exit
# ("Tracer caught signal 11") by chance, in any test that loads modules with TLS (OpenMP's).
# Without the interceptor, dynamic TLS blocks are still scanned as the heap blocks they are,
# reached from the thread's static TLS.
set(SLSDEM_TEST_ENV "SLSDEM_MODULE_PATH=${SLSDEM_BUILD_MODULE_DIR}"
    "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0"
    "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")

# slsdem_add_test(<name> SOURCES <files> [LABELS <labels>] [ARGS <args>])
function(slsdem_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LABELS;ARGS;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
  target_link_libraries(${name} PRIVATE slsdem_core m ${ARG_LIBRARIES})
  add_test(NAME ${name} COMMAND ${name} ${ARG_ARGS})
  set(timeout 300)
  if(ARG_TIMEOUT)
    set(timeout ${ARG_TIMEOUT})
  endif()
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${SLSDEM_TEST_ENV}" TIMEOUT ${timeout}
    LABELS "${ARG_LABELS}")
endfunction()

# The dynamics.dem kernel and the harness that drives it without the module
# runtime, for the kernel tests (tests/validation/dynamics_*), and OpenMP for
# those that run it threaded.
set(SLSDEM_DEM_KERNEL ${CMAKE_SOURCE_DIR}/tests/validation/dynamics_common/dem_harness.c
    ${CMAKE_SOURCE_DIR}/modules/dynamics/dem/contact.c
    ${CMAKE_SOURCE_DIR}/modules/dynamics/dem/dem_system.c)
set(SLSDEM_OPENMP_LIBS)
if(OpenMP_C_FOUND)
  set(SLSDEM_OPENMP_LIBS OpenMP::OpenMP_C)
endif()

file(GLOB_RECURSE SLSDEM_TEST_CMAKES ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT SLSDEM_TEST_CMAKES)
foreach(f ${SLSDEM_TEST_CMAKES})
  get_filename_component(dir ${f} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
