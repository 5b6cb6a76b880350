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
string(REPLACE ";" " " mpiexec_signals "${THINSHELL_MPIEXEC_SIGNALS}")
foreach(np 1 2)
  thinshell_test(interrupt_restart_np${np} NP ${np}
    COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_restart.py
            --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec "${mpiexec_signals}"
            --np ${np} --check ${PROJECT_SOURCE_DIR}/tools/check_output.py
            --workdir ${REL_RUN}/interrupt_np${np} ${ROLLUP} -load_steps 100 -mesh_size 0.15
    LABELS reliability TIMEOUT 600 FIXTURE interrupt_np${np})
endforeach()
# SIGTERM and SIGINT while a huge .geo is meshed (one process, no mpiexec): the run ends within
# seconds with the signal's exit status and one line, and no output folder (before, the handler
# only recorded the signal, which nothing polled until the first Newton iteration: hours later).
# -memory_limit 1e5 (GB) lets gmsh start on the 2.3e10 triangles the memory check would refuse.
foreach(sig TERM INT)
  thinshell_test(interrupt_setup_${sig}
    COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_setup.py
            --thinshell $<TARGET_FILE:thinshell_exe> --signal ${sig}
            --workdir ${REL_RUN}/interrupt_setup_${sig}
            ${PROJECT_SOURCE_DIR}/examples/plate_clamped.yaml -mesh_size 1e-5 -memory_limit 1e5
    LABELS reliability TIMEOUT 60)
endforeach()
# The same with edge unknowns (morley): the edge rotations are saved and read back, from 2
# ranks' output (stopped) into a restart on 2 ranks, compared with an uninterrupted run.
thinshell_test(interrupt_restart_morley_np2 NP 2
  COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/interrupt_restart.py
          --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec "${mpiexec_signals}"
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

# A write that fails mid-run (issue 27), once two steps are saved: a file size limit set on the
# ranks, a file system filled up (a tmpfs mounted for the test: skipped where the test may not
# mount one), and the output folder renamed away. The roll-up in 100 steps, so that the run is
# still going when the output stops taking more. Exit 1 with one error line naming the file and errno's text, no signal, the
# steps saved before intact and equal to an uninterrupted run's, summary.json saying so.
foreach(mode fsize tmpfs moved)
  foreach(np 1 2)
    thinshell_test(write_failure_${mode}_np${np} NP ${np}
      COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/write_failure.py
              --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec "${mpiexec_str}" --np ${np}
              --mode ${mode} --workdir ${REL_RUN}/write_failure_${mode}_np${np} ${ROLLUP}
              -load_steps 100 -mesh_size 0.15
      LABELS reliability TIMEOUT 300 PROPERTIES SKIP_RETURN_CODE 77)
  endforeach()
endforeach()

# The same with a disk that fills at a chosen byte (enospc_shim.c, preloaded), at points spread
# over all that the run writes: the failure falls in every part of the writes on every run (on a
# tmpfs where it falls depends on a race; there HDF5's own H5Ocopy crashed in 1 run of about 15).
# The roll-up in 5 steps on a mesh whose fields are chunked and compressed (HDF5 writes their
# chunks at once, the small datasets at the file's close).
add_library(enospc_shim MODULE enospc_shim.c)
target_link_libraries(enospc_shim PRIVATE ${CMAKE_DL_LIBS})
set_target_properties(enospc_shim PROPERTIES PREFIX "")
foreach(np 1 2)
  math(EXPR budgets "24 / ${np}")
  thinshell_test(write_failure_budget_np${np} NP ${np}
    COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/write_failure.py
            --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec "${mpiexec_str}" --np ${np}
            --mode budget --shim $<TARGET_FILE:enospc_shim> --budgets ${budgets}
            --workdir ${REL_RUN}/write_failure_budget_np${np} ${ROLLUP}
            -mesh_size 0.12 -load_steps 5 -output_compression 1
    LABELS reliability TIMEOUT 300)
endforeach()

# Outputs that fit (issue 27): every k-th step (and the last), a chosen set of fields, HDF5
# compression, and the estimate of what a run writes against a file size limit (exit 2 before
# the output folder exists). On 1 and 2 ranks.
foreach(what every fields compression estimate)
  foreach(np 1 2)
    thinshell_test(output_${what}_np${np} NP ${np}
      COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/output_options.py
              --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec "${mpiexec_str}" --np ${np}
              --check ${PROJECT_SOURCE_DIR}/tools/check_output.py
              --workdir ${REL_RUN}/output_${what}_np${np} --what ${what} ${ROLLUP}
      LABELS reliability TIMEOUT 300)
  endforeach()
endforeach()
# The arc-length path with -output_every larger than its steps: the steps at the limit points
# and the last are saved, and they pass check_output.py.
thinshell_test(output_every_arclength NP 2
  ARGS ${PROJECT_SOURCE_DIR}/examples/hinged_roof.yaml -output_every 1000
  OUTPUT ${REL_RUN}/output_every_arclength LABELS reliability TIMEOUT 300
  CHECK output ${CHECK_OUT} ${REL_RUN}/output_every_arclength
  CHECK events ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_saved_events.py
               ${REL_RUN}/output_every_arclength)
