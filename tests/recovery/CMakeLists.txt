# Recovered resultants and the error estimate (issue 25, items 1-2): the recovered moments at the
# middle of every edge of the clamped square and at the centers (tests/recovery/check_recovery.py
# against the series of tests/solver/plate_series.py), the same on 2 ranks, the output folder's
# node fields (tools/check_output.py), and the effectivity of the estimate (estimate over the
# true error, tools/effectivity.py) on the simply supported and clamped squares, the simply
# supported and clamped disks and Scordelis-Lo. About 40 s of CPU in all.
set(REC_RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CHECK_REC ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_recovery.py)
set(CHECK_OUT ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_output.py)
set(EFF ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tools/effectivity.py)
set(EX ${PROJECT_SOURCE_DIR}/examples)
set(REC LABELS recovery TIMEOUT 300 REJECT "PETSC ERROR|[Cc]ore dumped|Segmentation")
set(PLATE --E 1.092e6 --nu 0.3 --t 0.01)

# The clamped square's edges and center: within 1 % (h = 1/64) and 0.5 % (1/128) at the edges,
# 0.1 % at the center; 2 ranks agree with 1 to 1e-10.
thinshell_test(recovery_clamped_64 ARGS ${CMAKE_CURRENT_SOURCE_DIR}/clamped_edges.yaml
               OUTPUT ${REC_RUN}/clamped_64 ${REC}
               CHECK moments ${CHECK_REC} ${REC_RUN}/clamped_64 clamped --edge-tol 0.01
                     --center-tol 0.001
               CHECK output ${CHECK_OUT} ${REC_RUN}/clamped_64)
thinshell_test(recovery_clamped_128 ARGS ${CMAKE_CURRENT_SOURCE_DIR}/clamped_edges.yaml
               -mesh_size 0.0078125 OUTPUT ${REC_RUN}/clamped_128 ${REC}
               CHECK moments ${CHECK_REC} ${REC_RUN}/clamped_128 clamped --edge-tol 0.005
                     --center-tol 0.001)
thinshell_test(recovery_clamped_64_np2 NP 2 ARGS ${CMAKE_CURRENT_SOURCE_DIR}/clamped_edges.yaml
               OUTPUT ${REC_RUN}/clamped_64_np2 ${REC} REQUIRES recovery_clamped_64
               CHECK moments ${CHECK_REC} ${REC_RUN}/clamped_64_np2 clamped --edge-tol 0.01
                     --center-tol 0.001 --compare ${REC_RUN}/clamped_64 --rtol 1e-10
               CHECK output ${CHECK_OUT} ${REC_RUN}/clamped_64_np2 --compare
                     ${REC_RUN}/clamped_64 --rtol 1e-9)
# The simply supported square's center: as the triangle's own value or better.
thinshell_test(recovery_ss_64 ARGS ${CMAKE_CURRENT_SOURCE_DIR}/ss_edges.yaml
               OUTPUT ${REC_RUN}/ss_64 ${REC}
               CHECK moments ${CHECK_REC} ${REC_RUN}/ss_64 ss --center-tol 0.001)

# Effectivity within 0.7 to 1.5: closed forms where there are (Navier's series, the disks), a
# mesh 4 or 8 times finer (its recovered fields) where there are none.
set(EFFECTIVE --min 0.7 --max 1.5)
thinshell_test(effectivity_ss_square ARGS ${EX}/plate_simply_supported.yaml -mesh_size 0.03125
               OUTPUT ${REC_RUN}/eff_ss_square ${REC}
               CHECK ratio ${EFF} ${REC_RUN}/eff_ss_square ${PLATE} --exact ss_square --q 1e-4
                     ${EFFECTIVE})
thinshell_test(effectivity_ss_disk ARGS ${CMAKE_CURRENT_SOURCE_DIR}/disk_simply_supported.yaml
               OUTPUT ${REC_RUN}/eff_ss_disk ${REC}
               CHECK ratio ${EFF} ${REC_RUN}/eff_ss_disk ${PLATE} --exact ss_disk --q 1e-4
                     ${EFFECTIVE})
thinshell_test(effectivity_clamped_disk ARGS ${EX}/disk_clamped.yaml
               OUTPUT ${REC_RUN}/eff_clamped_disk ${REC}
               CHECK ratio ${EFF} ${REC_RUN}/eff_clamped_disk ${PLATE} --exact clamped_disk
                     --q 1e-4 ${EFFECTIVE})
thinshell_test(effectivity_clamped_square ARGS ${EX}/plate_clamped.yaml -mesh_size 0.03125
               OUTPUT ${REC_RUN}/eff_clamped_square ${REC} REQUIRES recovery_clamped_128
               CHECK ratio ${EFF} ${REC_RUN}/eff_clamped_square ${PLATE}
                     --reference ${REC_RUN}/clamped_128 ${EFFECTIVE})
thinshell_test(effectivity_scordelis_ref ARGS ${EX}/scordelis_lo.yaml -mesh_size 0.25
               OUTPUT ${REC_RUN}/eff_scordelis_ref ${REC} FIXTURE effectivity_scordelis_ref)
thinshell_test(effectivity_scordelis ARGS ${EX}/scordelis_lo.yaml -mesh_size 1
               OUTPUT ${REC_RUN}/eff_scordelis ${REC} REQUIRES effectivity_scordelis_ref
               CHECK ratio ${EFF} ${REC_RUN}/eff_scordelis --E 4.32e8 --nu 0 --t 0.25
                     --reference ${REC_RUN}/eff_scordelis_ref --param cylinder_y ${EFFECTIVE})
