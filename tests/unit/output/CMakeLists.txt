slsdem_add_test(unit_output SOURCES test_output.c LABELS unit TIMEOUT 120)
slsdem_add_test(unit_output_crash SOURCES test_output_crash.c LABELS unit TIMEOUT 120)
slsdem_add_test(unit_output_kill_points SOURCES test_output_kill_points.c LABELS unit TIMEOUT 300)

# The XDMF sidecar must be well-formed XML of the expected shape (checked with
# Python's XML parser, h5py when present, and xmllint when present). Skipped
# (exit 77) without python3.
find_program(SLSDEM_PYTHON3 python3)
if(SLSDEM_PYTHON3)
  add_test(NAME unit_output_xdmf
           COMMAND ${SLSDEM_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_xdmf.py
                   $<TARGET_FILE:unit_output> ${CMAKE_CURRENT_BINARY_DIR}/xdmf_check)
else()
  add_test(NAME unit_output_xdmf COMMAND sh -c "echo 'python3 not found: skipped'; exit 77")
endif()
set_tests_properties(unit_output_xdmf PROPERTIES SKIP_RETURN_CODE 77 LABELS unit TIMEOUT 120
                     ENVIRONMENT "${SLSDEM_TEST_ENV}")

# ParaView opens the sidecar the way a user does (pvpython); skipped (77) when
# ParaView's Python is not installed.
find_program(SLSDEM_PVPYTHON pvpython)
if(SLSDEM_PVPYTHON)
  add_test(NAME unit_output_paraview
           COMMAND ${SLSDEM_PVPYTHON} --force-offscreen-rendering
                   ${CMAKE_CURRENT_SOURCE_DIR}/check_paraview.py
                   $<TARGET_FILE:unit_output> ${CMAKE_CURRENT_BINARY_DIR}/paraview_check)
else()
  add_test(NAME unit_output_paraview COMMAND sh -c "echo 'pvpython not found: skipped'; exit 77")
endif()
set_tests_properties(unit_output_paraview PROPERTIES SKIP_RETURN_CODE 77 LABELS unit TIMEOUT 120
                     ENVIRONMENT "${SLSDEM_TEST_ENV}")
