# Accuracy on demand (issue 13): -accuracy tol on the plates and Scordelis-Lo with morley ends
# with a true error (against the published answer) at most 1.5 tol and an estimate within a
# factor 3 of it; an unreachable target ends with exit 1 and the best estimate; 2 ranks.
# Small starting meshes (plates h = a/8, the roof h = 2): about 30 s of CPU in all.
set(ACC_RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CHECK_ACC ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_accuracy.py)

# thinshell_accuracy(NAME CASE case TARGET tol [NP n] [EXIT_CODE rc] [CHECK args...] [ARGS ...])
function(thinshell_accuracy name)
  cmake_parse_arguments(A "" "CASE;TARGET;NP;EXIT_CODE" "ARGS;CHECK" ${ARGN})
  if(NOT A_NP)
    set(A_NP 1)
  endif()
  if(NOT A_EXIT_CODE)
    set(A_EXIT_CODE 0)
  endif()
  set(out ${ACC_RUN}/${name})
  set(cmd ${THINSHELL_MPIEXEC} -n ${A_NP} $<TARGET_FILE:thinshell_exe>
          ${PROJECT_SOURCE_DIR}/examples/${A_CASE}.yaml -accuracy ${A_TARGET} ${A_ARGS}
          -output ${out})
  string(REPLACE ";" "|" cmd "${cmd}")
  add_test(NAME accuracy_${name}
           COMMAND ${CMAKE_COMMAND} -DCMD=${cmd} -DEXIT_CODE=${A_EXIT_CODE}
                   -DWORKDIR=${CMAKE_BINARY_DIR} "-DMATCH=accuracy: mesh 3 "
                   "-DREJECT=PETSC ERROR|[Cc]ore dumped|Segmentation"
                   -P ${PROJECT_SOURCE_DIR}/tests/e2e/expect.cmake)
  set_tests_properties(accuracy_${name} PROPERTIES TIMEOUT 300 LABELS accuracy
                       PROCESSORS ${A_NP} FIXTURES_SETUP accuracy_${name})
  add_test(NAME accuracy_${name}_check COMMAND ${CHECK_ACC} ${out} ${A_TARGET} ${A_CHECK})
  set_tests_properties(accuracy_${name}_check PROPERTIES TIMEOUT 60 LABELS accuracy
                       FIXTURES_REQUIRED accuracy_${name})
endfunction()

foreach(tol 1e-2 1e-3)
  thinshell_accuracy(ss_${tol} CASE plate_simply_supported TARGET ${tol} ARGS -mesh_size 0.125)
  thinshell_accuracy(clamped_${tol} CASE plate_clamped TARGET ${tol} ARGS -mesh_size 0.125)
  thinshell_accuracy(scordelis_${tol} CASE scordelis_lo TARGET ${tol} ARGS -mesh_size 2)
endforeach()
thinshell_accuracy(clamped_1e-2_np2 CASE plate_clamped TARGET 1e-2 NP 2 ARGS -mesh_size 0.125)
# Out of reach: h = 1/8, 1/16, 1/32 (7483 unknowns) fit, the next (about 3e4) does not.
thinshell_accuracy(unreachable CASE plate_simply_supported TARGET 1e-6 EXIT_CODE 1
                   ARGS -mesh_size 0.125 -accuracy_max_unknowns 10000 CHECK --unreached)
