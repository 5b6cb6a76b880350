# Assembly and solver tests (MPI, PETSc main), run on 1 and 2 ranks.
add_executable(test_jacobian test_jacobian.cpp)
target_link_libraries(test_jacobian PRIVATE thinshell GTest::gtest)
target_compile_definitions(test_jacobian PRIVATE THINSHELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(np 1 2)
  add_test(NAME jacobian_np${np} COMMAND ${THINSHELL_MPIEXEC} -n ${np} $<TARGET_FILE:test_jacobian>)
  set_tests_properties(jacobian_np${np} PROPERTIES TIMEOUT 300 LABELS solver PROCESSORS ${np})
endforeach()
