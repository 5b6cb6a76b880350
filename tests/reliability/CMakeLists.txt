# Failed solves, interrupted and restarted runs, restart errors (issue 6).
set(REL_RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(REL_CASES ${PROJECT_SOURCE_DIR}/tests/bad_inputs/cases)
set(ROLLUP ${PROJECT_SOURCE_DIR}/tests/solver/cases/rollup_quarter.yaml)
set(EXPECT ${PROJECT_SOURCE_DIR}/tests/e2e/expect.cmake)
set(NOISE "PETSC ERROR|[Cc]ore dumped|Segmentation")
set(CHECK_OUT ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_output.py)

# A case built to diverge: the right edge pushed onto the clamped left one (-1, 0, 0) in 4 steps
# with 2 cutbacks. Three substeps converge, then Newton fails for good: exit 1, a message saying
# what failed and what to try, and the converged steps stay in solution.h5 and summary.json.
# The hinge model: restart_no_edge_rotations below needs a run without edge unknowns.
foreach(np 1 2)
  set(name diverge_np${np})
  set(cmd ${THINSHELL_MPIEXEC} -n ${np} $<TARGET_FILE:thinshell_exe> ${REL_CASES}/good.yaml
          -model_bending hinge -bc_clamped left -bc_displace right -bc_displace_right -1,0,0 -load_pressure 0
          -load_steps 4 -load_max_cutbacks 2 -output ${REL_RUN}/${name})
  string(REPLACE ";" "|" cmd "${cmd}")
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DCMD=${cmd} -DEXIT_CODE=1
           "-DMATCH=thinshell: error: Newton failed [^\n]*converged step\\(s\\) are saved[^\n]*try more load steps"
           "-DCOUNT_REGEX=thinshell: error:" -DCOUNT=1 "-DREJECT=${NOISE}" -P ${EXPECT})
  set_tests_properties(${name} PROPERTIES LABELS reliability PROCESSORS ${np} TIMEOUT 120
                       FIXTURES_SETUP ${name})
  if(THINSHELL_PYTHON)
    add_test(NAME ${name}_output COMMAND ${CHECK_OUT} ${REL_RUN}/${name})
    add_test(NAME ${name}_summary
             COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
                     ${REL_RUN}/${name} --converged-steps 1 --message "Newton failed" "more load steps")
    set_tests_properties(${name}_output ${name}_summary PROPERTIES LABELS reliability TIMEOUT 60
                         FIXTURES_REQUIRED ${name})
  endif()
endforeach()

# SIGTERM after the second saved step, restart, compare with an uninterrupted run to 1e-10.
# The roll-up (moment load: the restart rebuilds the unwrapped end rotation by replaying the
# saved steps), 100 steps on a finer mesh so that the run lasts a few seconds (with the secant
# predictor a step takes about 4 Newton iterations).
if(THINSHELL_PYTHON)
  string(REPLACE ";" " " mpiexec_str "${THINSHELL_MPIEXEC}")
  foreach(np 1 2)
    add_test(NAME interrupt_restart_np${np}
             COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_restart.py
                     --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec "${mpiexec_str}"
                     --np ${np} --check ${PROJECT_SOURCE_DIR}/tools/check_output.py
                     --workdir ${REL_RUN}/interrupt_np${np} ${ROLLUP}
                     -load_steps 100 -mesh_size 0.15)
    set_tests_properties(interrupt_restart_np${np} PROPERTIES LABELS reliability
                         PROCESSORS ${np} TIMEOUT 600 FIXTURES_SETUP interrupt_np${np})
  endforeach()
  # The same with edge unknowns (morley): the edge rotations are saved and read back, from 2
  # ranks' output (stopped) into a restart on 2 ranks, compared with an uninterrupted run.
  add_test(NAME interrupt_restart_morley_np2
           COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_restart.py
                   --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec "${mpiexec_str}"
                   --np 2 --check ${PROJECT_SOURCE_DIR}/tools/check_output.py
                   --workdir ${REL_RUN}/interrupt_morley_np2 ${ROLLUP}
                   -load_steps 60 -mesh_size 0.2 -model_bending morley)
  set_tests_properties(interrupt_restart_morley_np2 PROPERTIES LABELS reliability
                       PROCESSORS 2 TIMEOUT 600)
endif()

# Restart errors: exit 2, one line, the output folder untouched.
function(restart_error name match)
  set(out ${REL_RUN}/${name}_out)
  set(cmd ${THINSHELL_MPIEXEC} -n 2 $<TARGET_FILE:thinshell_exe> ${ARGN} -output ${out})
  string(REPLACE ";" "|" cmd "${cmd}")
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DCMD=${cmd} -DEXIT_CODE=2 -DOUTDIR=${out}
           "-DMATCH=thinshell: error: ${match}" "-DCOUNT_REGEX=thinshell: error:" -DCOUNT=1
           "-DREJECT=${NOISE}" -P ${PROJECT_SOURCE_DIR}/tests/bad_inputs/run_bad.cmake)
  set_tests_properties(${name} PROPERTIES LABELS reliability PROCESSORS 2 TIMEOUT 60)
endfunction()
restart_error(restart_missing "-restart [^\n]*no_such_run: there is no '[^']*solution.h5'"
              ${REL_CASES}/good.yaml -restart ${REL_RUN}/no_such_run)
restart_error(restart_other_mesh "-restart [^\n]*its solution.h5 has [0-9]+ vertices, this mesh has [0-9]+"
              ${REL_CASES}/good.yaml -mesh_size 0.2 -restart ${REL_RUN}/diverge_np2)
set_tests_properties(restart_other_mesh PROPERTIES FIXTURES_REQUIRED diverge_np2)
# A run without edge unknowns cannot restart one with them.
restart_error(restart_no_edge_rotations
              "-restart [^\n]*its solution.h5 holds no edge rotations [^\n]*-model_bending morley"
              ${REL_CASES}/good.yaml -model_bending morley -restart ${REL_RUN}/diverge_np2)
set_tests_properties(restart_no_edge_rotations PROPERTIES FIXTURES_REQUIRED diverge_np2)

# Errors that are not the user's input keep PETSc's traceback (exit 1): an unknown PETSc type.
set(cmd ${THINSHELL_MPIEXEC} -n 2 $<TARGET_FILE:thinshell_exe> ${REL_CASES}/good.yaml
        -snes_type no_such_snes -output ${REL_RUN}/internal_error)
string(REPLACE ";" "|" cmd "${cmd}")
add_test(NAME internal_error_traceback COMMAND ${CMAKE_COMMAND} -DCMD=${cmd} -DEXIT_CODE=1
         "-DMATCH=PETSC ERROR.*no_such_snes" -P ${EXPECT})
set_tests_properties(internal_error_traceback PROPERTIES LABELS reliability PROCESSORS 2
                     TIMEOUT 60)
