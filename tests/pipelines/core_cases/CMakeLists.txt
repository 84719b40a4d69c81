# Core hard cases through the command line: zero and one particle, an interrupted run.
set(fixture_dir ${CMAKE_BINARY_DIR}/tests/pipelines/bad_input/fixtures) # the template module
set(expect ${CMAKE_SOURCE_DIR}/tests/abi/expect.sh)
set(scratch ${CMAKE_CURRENT_BINARY_DIR}/scratch)
file(MAKE_DIRECTORY ${scratch})
foreach(case zero_particles one_particle)
  add_test(NAME core_${case}
    COMMAND sh ${expect} 0 "done, t = 0.001 s" -- $<TARGET_FILE:slsdem> run
            ${CMAKE_CURRENT_SOURCE_DIR}/${case}.yaml --module-path ${fixture_dir}
    WORKING_DIRECTORY ${scratch})
  set_tests_properties(core_${case} PROPERTIES LABELS "pipeline")
endforeach()
add_test(NAME core_interrupted_run
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/interrupt.sh $<TARGET_FILE:slsdem> ${fixture_dir}
          ${CMAKE_CURRENT_SOURCE_DIR}/interrupted.yaml ${CMAKE_BINARY_DIR}/tests/tools/h5_stats)
set_tests_properties(core_interrupted_run PROPERTIES LABELS "pipeline" TIMEOUT 120)
# New powder takes its layer's temperature: frame 1 holds the 300 K bed and the 350 K layer.
add_test(NAME core_layer_temperature
  COMMAND sh -c "\"$1\" run \"$2\" --quiet --module-path \"$3\" && \"$4\" layer_temperature.h5 /frames/000001/temperature | awk '{ exit !($1 > 128 && $2 == 300 && $3 == 350) }'"
          sh $<TARGET_FILE:slsdem> ${CMAKE_CURRENT_SOURCE_DIR}/layer_temperature.yaml
          ${SLSDEM_BUILD_MODULE_DIR} ${CMAKE_BINARY_DIR}/tests/tools/h5_stats
  WORKING_DIRECTORY ${scratch})
set_tests_properties(core_layer_temperature PROPERTIES LABELS "pipeline")
# A checkpoint with frozen grains continued with freezing off: the first run freezes grains
# (the checkpoint's flags sum to more than 0), the restart's frames, checkpoint and metric
# hold none.
add_test(NAME core_frozen_restart
  COMMAND sh -c "rm -f frozen_restart*.h5 off*.h5 && \"$1\" run \"$2\" --quiet --module-path \"$3\" && \"$4\" frozen_restart.ckpt.h5 /particles/dynamics.dem.frozen | awk '{ exit !($4 > 0) }' && \"$1\" run \"$2\" --quiet --module-path \"$3\" --restart frozen_restart.ckpt.h5 --set run.end_time=3.0e-5 --set modules.dynamics.dem.freeze_depth=0 --set outputs.file=off.h5 --set outputs.checkpoint.file=off.ckpt.h5 --metrics-tsv off.tsv && for f in /frames/000000 /frames/000001; do \"$4\" off.h5 $f/dynamics.dem.frozen | awk '{ exit !($1 > 0 && $4 == 0) }' || exit 1; done && \"$4\" off.ckpt.h5 /particles/dynamics.dem.frozen | awk '{ exit !($4 == 0) }' && awk -F '\t' '$1 == \"dynamics.dem.frozen\" { z = ($2 == 0) } END { exit !z }' off.tsv"
          sh $<TARGET_FILE:slsdem> ${CMAKE_CURRENT_SOURCE_DIR}/frozen_restart.yaml
          ${SLSDEM_BUILD_MODULE_DIR} ${CMAKE_BINARY_DIR}/tests/tools/h5_stats
  WORKING_DIRECTORY ${scratch})
set_tests_properties(core_frozen_restart PROPERTIES LABELS "pipeline")
