set(DEM ${CMAKE_SOURCE_DIR}/modules/dynamics/dem)
set(libs)
if(OpenMP_C_FOUND)
  set(libs OpenMP::OpenMP_C)
endif()
slsdem_add_test(validation_dynamics_census SOURCES test_census.c
  ${CMAKE_SOURCE_DIR}/tests/validation/dynamics_common/dem_harness.c ${DEM}/contact.c ${DEM}/dem_system.c
  ${DEM}/step_census.c LIBRARIES ${libs} LABELS validation)
