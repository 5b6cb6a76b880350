# Accuracy on demand (issues 13, 25): -accuracy tol on the plates and Scordelis-Lo with morley ends
# with a true error (against the published answer) at most 1.5 tol and an estimate within a
# factor 3 of it; an unreachable target ends with exit 1 and the best estimate; 2 ranks.
# Small starting meshes (plates h = a/8, the roof h = 2): about 30 s of CPU in all.
set(ACC_RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CHECK_ACC ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_accuracy.py)

set(ACC LABELS accuracy TIMEOUT 300 WORKDIR ${CMAKE_BINARY_DIR} MATCH "accuracy: mesh 3 "
        REJECT "PETSC ERROR|[Cc]ore dumped|Segmentation")

# thinshell_accuracy(NAME CASE TOL ...): the example CASE with -accuracy TOL, on 1 rank (NP to
# change it), into runs/NAME: the test accuracy_NAME (thinshell_test(),
# tests/cmake/ThinshellTest.cmake), which must reach a third mesh; its CHECK reads the folder.
function(thinshell_accuracy name case tol)
  thinshell_test(accuracy_${name} NP 1
                 ARGS ${PROJECT_SOURCE_DIR}/examples/${case}.yaml -accuracy ${tol}
                 OUTPUT ${ACC_RUN}/${name} ${ACC} ${ARGN})
endfunction()

foreach(tol 1e-2 1e-3)
  thinshell_accuracy(ss_${tol} plate_simply_supported ${tol} ARGS -mesh_size 0.125
                     CHECK check ${CHECK_ACC} ${ACC_RUN}/ss_${tol} ${tol})
  thinshell_accuracy(clamped_${tol} plate_clamped ${tol} ARGS -mesh_size 0.125
                     CHECK check ${CHECK_ACC} ${ACC_RUN}/clamped_${tol} ${tol})
  thinshell_accuracy(scordelis_${tol} scordelis_lo ${tol} ARGS -mesh_size 2
                     CHECK check ${CHECK_ACC} ${ACC_RUN}/scordelis_${tol} ${tol})
endforeach()
thinshell_accuracy(clamped_1e-2_np2 plate_clamped 1e-2 NP 2 ARGS -mesh_size 0.125
                   CHECK check ${CHECK_ACC} ${ACC_RUN}/clamped_1e-2_np2 1e-2)
# Out of reach (uniform meshes): h = 1/8, 1/16, 1/32 (7483 unknowns) fit, the next (about 3e4)
# does not.
thinshell_accuracy(unreachable plate_simply_supported 1e-6 EXIT_CODE 1
                   ARGS -mesh_size 0.125 -accuracy_max_unknowns 10000 -accuracy_adapt false
                   CHECK check ${CHECK_ACC} ${ACC_RUN}/unreachable 1e-6 --unreached)

# Issue 25: a .msh has no geometry to remesh: its triangles are split in four per mesh (uniform;
# the curved roof's split keeps its facets, which the run says). 2 ranks for the flat square.
thinshell_accuracy(msh_split_1e-3 plate_simply_supported 1e-3 NP 2
                   ARGS -mesh_file ${PROJECT_SOURCE_DIR}/tests/meshes/square_msh4.msh
                   CHECK check ${CHECK_ACC} ${ACC_RUN}/msh_split_1e-3 1e-3 --split)
thinshell_accuracy(msh_split_curved_1e-2 scordelis_lo 1e-2
                   ARGS -mesh_file ${PROJECT_SOURCE_DIR}/tests/meshes/scordelis_quarter_coarse.msh
                   CHECK check ${CHECK_ACC} ${ACC_RUN}/msh_split_curved_1e-2 1e-2 --split=faceted)

# Issue 25: adaptive meshes (the default; about 2e5 unknowns, 9 s; uniform meshes need 1.3e6,
# docs/verification/adaptive.md) on the clamped square under a central point load, where the
# error concentrates at the load (the reference: the series of tests/solver/plate_series.py);
# the recovered edge moment of the clamped square as the accuracy quantity (-reference_field
# moment_nodal), on uniform meshes and on adapted ones (graded: without the grading the adapted
# meshes' edge moment oscillated and did not reach 1e-3 in memory, docs/guide/accuracy.md; now
# about 1.8e5 unknowns, 11 s).
thinshell_accuracy(point_adapt_1e-3 plate_clamped_point 1e-3 MATCH "accuracy: mesh 4 "
                   CHECK check ${CHECK_ACC} ${ACC_RUN}/point_adapt_1e-3 1e-3)
thinshell_test(accuracy_edge_moment_1e-3 NP 1
               ARGS ${CMAKE_CURRENT_SOURCE_DIR}/clamped_edge_moment.yaml -accuracy 1e-3
               -accuracy_adapt false OUTPUT ${ACC_RUN}/edge_moment_1e-3 ${ACC}
               CHECK check ${CHECK_ACC} ${ACC_RUN}/edge_moment_1e-3 1e-3)
thinshell_test(accuracy_edge_moment_adapt_1e-3 NP 1
               ARGS ${CMAKE_CURRENT_SOURCE_DIR}/clamped_edge_moment.yaml -accuracy 1e-3
               OUTPUT ${ACC_RUN}/edge_moment_adapt_1e-3 ${ACC} MATCH "accuracy: mesh 4 "
               CHECK check ${CHECK_ACC} ${ACC_RUN}/edge_moment_adapt_1e-3 1e-3)
