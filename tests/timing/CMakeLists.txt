# Timing in summary.json (issue 27, item 4): every analysis counts each phase once, setup_s +
# solve_s <= total_s and the assembly inside the solve (tests/timing/check_timing.py; the meaning
# in docs/guide/output.md#timing). Small cases, about 20 s in all.
set(TIM_RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CHECK_TIMING ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_timing.py)
set(EX ${PROJECT_SOURCE_DIR}/examples)
set(TIM LABELS reliability TIMEOUT 300 REJECT "PETSC ERROR|[Cc]ore dumped|Segmentation")

# timing_run(NAME ... ): thinshell into runs/NAME (the test timing_NAME, tests/cmake/
# ThinshellTest.cmake), then timing_NAME_timing checks its summary.json.
function(timing_run name)
  thinshell_test(timing_${name} OUTPUT ${TIM_RUN}/${name} ${TIM} ${ARGN}
                 CHECK timing ${CHECK_TIMING} ${TIM_RUN}/${name})
endfunction()

# Load control on the nonlinear model (the pinched hemisphere in 3 steps), 2 ranks.
timing_run(load_control NP 2 ARGS ${EX}/pinched_hemisphere.yaml -mesh_size 1 -model_linear false
           -load_steps 3)
# The linear model.
timing_run(linear NP 1 ARGS ${EX}/plate_simply_supported.yaml -mesh_size 0.125 -model_linear)
# Arc-length stopped by its step limit (exit 1, a failed run's summary), and its -restart to the
# end of the path.
timing_run(arclength_stopped NP 1 EXIT_CODE 1 ARGS ${EX}/hinged_roof.yaml -mesh_size 16
           -load_steps 8)
timing_run(arclength_restart NP 2 ARGS ${EX}/hinged_roof.yaml -mesh_size 16
           -restart ${TIM_RUN}/arclength_stopped REQUIRES timing_arclength_stopped)
# Linear buckling: the eigensolve (done before the output folder opens) is solve time, not setup
# (it was both: setup 3.60 s, solve 3.30 s, total 3.78 s for the plate below on 2 ranks).
timing_run(buckling NP 2 ARGS ${EX}/plate_buckling.yaml)
timing_run(buckling_strip NP 1 ARGS ${EX}/euler_strip_buckling.yaml -mesh_size 0.25)
# -accuracy: the summary is the finest mesh's run.
timing_run(accuracy NP 1 ARGS ${EX}/plate_simply_supported.yaml -mesh_size 0.125 -accuracy 1e-2)

# The checker fails on a summary with one error each (a phase counted twice, negative, null or
# missing values, the assembly outside the solve, an -accuracy run longer than its mesh).
thinshell_test(timing_checker_detects_errors COMMAND ${CHECK_TIMING} --self-test
               LABELS reliability TIMEOUT 60)
