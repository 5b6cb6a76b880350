# Failed solves, interrupted and restarted runs, restart errors (issue 6).
set(REL_RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(REL_CASES ${PROJECT_SOURCE_DIR}/tests/bad_inputs/cases)
set(ROLLUP ${PROJECT_SOURCE_DIR}/tests/solver/cases/rollup_quarter.yaml)
set(NOISE "PETSC ERROR|[Cc]ore dumped|Segmentation")
set(CHECK_OUT ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_output.py)

# A case built to diverge: the right edge pushed onto the clamped left one (-1, 0, 0) in 4 steps
# with 2 cutbacks. Three substeps converge, then Newton fails for good: exit 1, a message saying
# what failed and what to try, and the converged steps stay in solution.h5 and summary.json.
# The hinge model: restart_no_edge_rotations below needs a run without edge unknowns.
foreach(np 1 2)
  set(name diverge_np${np})
  thinshell_test(${name} NP ${np}
    ARGS ${REL_CASES}/good.yaml -model_bending hinge -bc_clamped left -bc_displace right
         -bc_displace_right -1,0,0 -load_pressure 0 -load_steps 4 -load_max_cutbacks 2
    OUTPUT ${REL_RUN}/${name} EXIT_CODE 1
    MATCH "thinshell: error: Newton failed [^\n]*converged step\\(s\\) are saved[^\n]*try more load steps"
    COUNT_REGEX "thinshell: error:" COUNT 1 REJECT "${NOISE}" LABELS reliability TIMEOUT 120
    CHECK output ${CHECK_OUT} ${REL_RUN}/${name}
    CHECK summary ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_summary.py
                  ${REL_RUN}/${name} --converged-steps 1 --message "Newton failed" "more load steps")
endforeach()

# SIGTERM after the second saved step, restart, compare with an uninterrupted run to 1e-10.
# The roll-up (moment load: the restart rebuilds the unwrapped end rotation by replaying the
# saved steps), 100 steps on a finer mesh so that the run lasts a few seconds (with the secant
# predictor a step takes about 4 Newton iterations).
string(REPLACE ";" " " mpiexec_str "${THINSHELL_MPIEXEC}")
foreach(np 1 2)
  thinshell_test(interrupt_restart_np${np} NP ${np}
    COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_restart.py
            --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec "${mpiexec_str}"
            --np ${np} --check ${PROJECT_SOURCE_DIR}/tools/check_output.py
            --workdir ${REL_RUN}/interrupt_np${np} ${ROLLUP} -load_steps 100 -mesh_size 0.15
    LABELS reliability TIMEOUT 600 FIXTURE interrupt_np${np})
endforeach()
# The same with edge unknowns (morley): the edge rotations are saved and read back, from 2
# ranks' output (stopped) into a restart on 2 ranks, compared with an uninterrupted run.
thinshell_test(interrupt_restart_morley_np2 NP 2
  COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_restart.py
          --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec "${mpiexec_str}"
          --np 2 --check ${PROJECT_SOURCE_DIR}/tools/check_output.py
          --workdir ${REL_RUN}/interrupt_morley_np2 ${ROLLUP}
          -load_steps 60 -mesh_size 0.2 -model_bending morley
  LABELS reliability TIMEOUT 600)

# Restart errors: exit 2, one line, the output folder (runs/NAME_out) untouched.
set(RESTART_ERROR NP 2 EXIT_CODE 2 COUNT_REGEX "thinshell: error:" COUNT 1 REJECT "${NOISE}"
                  OUTPUT_AFTER EMPTY LABELS reliability TIMEOUT 60)
thinshell_test(restart_missing ${RESTART_ERROR}
  ARGS ${REL_CASES}/good.yaml -restart ${REL_RUN}/no_such_run OUTPUT ${REL_RUN}/restart_missing_out
  MATCH "thinshell: error: -restart [^\n]*no_such_run: there is no '[^']*solution.h5'")
thinshell_test(restart_other_mesh ${RESTART_ERROR}
  ARGS ${REL_CASES}/good.yaml -mesh_size 0.2 -restart ${REL_RUN}/diverge_np2
  OUTPUT ${REL_RUN}/restart_other_mesh_out REQUIRES diverge_np2
  MATCH "thinshell: error: -restart [^\n]*its solution.h5 has [0-9]+ vertices, this mesh has [0-9]+")
# A run without edge unknowns cannot restart one with them.
thinshell_test(restart_no_edge_rotations ${RESTART_ERROR}
  ARGS ${REL_CASES}/good.yaml -model_bending morley -restart ${REL_RUN}/diverge_np2
  OUTPUT ${REL_RUN}/restart_no_edge_rotations_out REQUIRES diverge_np2
  MATCH "thinshell: error: -restart [^\n]*its solution.h5 holds no edge rotations [^\n]*-model_bending morley")

# Errors that are not the user's input keep PETSc's traceback (exit 1): an unknown PETSc type.
thinshell_test(internal_error_traceback NP 2
  ARGS ${REL_CASES}/good.yaml -snes_type no_such_snes OUTPUT ${REL_RUN}/internal_error
  EXIT_CODE 1 MATCH "PETSC ERROR.*no_such_snes" LABELS reliability TIMEOUT 60)
