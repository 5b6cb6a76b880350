# Assembly and solver tests (MPI, PETSc main), run on 1 and 2 ranks.
add_executable(test_jacobian test_jacobian.cpp ${PROJECT_SOURCE_DIR}/tests/mpi/main.cpp)
target_link_libraries(test_jacobian PRIVATE thinshell GTest::gtest)
target_compile_definitions(test_jacobian PRIVATE THINSHELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(np 1 2)
  add_test(NAME jacobian_np${np} COMMAND ${THINSHELL_MPIEXEC} -n ${np} $<TARGET_FILE:test_jacobian>)
  set_tests_properties(jacobian_np${np} PROPERTIES TIMEOUT 300 LABELS solver PROCESSORS ${np})
endforeach()

# The plate examples as verification tests: within 1 % of the analytic center deflection
# (mesh size 1/64 as in the examples), through the nonlinear path, through -model_linear and
# with the mid-edge bending model, and the same answer on 1 and 2 ranks.
set(RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CHECK_REF ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.py)
set(CHECK_OUT ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_output.py)
foreach(plate plate_simply_supported plate_clamped)
  foreach(variant nonlinear linear midedge)
    set(extra_args "")
    if(variant STREQUAL linear)
      set(extra_args -model_linear)
    elseif(variant STREQUAL midedge)
      set(extra_args -model_bending midedge)
    endif()
    foreach(np 1 2)
      set(name ${plate}_${variant}_np${np})
      add_test(NAME ${name}
               COMMAND ${THINSHELL_MPIEXEC} -n ${np} $<TARGET_FILE:thinshell_exe>
                       ${PROJECT_SOURCE_DIR}/examples/${plate}.yaml ${extra_args}
                       -output ${RUN}/${name})
      set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS "solver;examples"
                           PROCESSORS ${np} FIXTURES_SETUP ${name})
      add_test(NAME ${name}_reference COMMAND ${CHECK_REF} ${RUN}/${name} 0.01)
      add_test(NAME ${name}_output COMMAND ${CHECK_OUT} ${RUN}/${name})
      set_tests_properties(${name}_reference ${name}_output PROPERTIES TIMEOUT 120
                           LABELS "solver;examples" FIXTURES_REQUIRED ${name})
    endforeach()
    add_test(NAME ${plate}_${variant}_ranks_agree
             COMMAND ${CHECK_OUT} ${RUN}/${plate}_${variant}_np1
                     --compare ${RUN}/${plate}_${variant}_np2 --rtol 1e-9)
    set_tests_properties(${plate}_${variant}_ranks_agree PROPERTIES TIMEOUT 120
                         LABELS "solver;examples"
                         FIXTURES_REQUIRED "${plate}_${variant}_np1;${plate}_${variant}_np2")
  endforeach()
endforeach()

# solver_case(NAME LABELS TOLERANCE ARGS...): run thinshell ARGS into ${RUN}/NAME, then check its
# reference probe within TOLERANCE (relative) as NAME_reference.
function(solver_case name labels tol)
  add_test(NAME ${name} COMMAND $<TARGET_FILE:thinshell_exe> ${ARGN} -output ${RUN}/${name})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS "${labels}" FIXTURES_SETUP ${name})
  add_test(NAME ${name}_reference COMMAND ${CHECK_REF} ${RUN}/${name} ${tol})
  set_tests_properties(${name}_reference PROPERTIES TIMEOUT 60 LABELS "${labels}"
                       FIXTURES_REQUIRED ${name})
endfunction()
set(EX ${PROJECT_SOURCE_DIR}/examples)

# The thinnest plate of the stability range converges with the default tolerances.
solver_case(thin_plate_1e-5 solver 0.01 ${CMAKE_CURRENT_SOURCE_DIR}/cases/thin_plate_1e-5.yaml)

# Large rotations under a moment load: a quarter of the roll-up, against the elastica (3 %).
solver_case(rollup_quarter solver 0.03 ${CMAKE_CURRENT_SOURCE_DIR}/cases/rollup_quarter.yaml)

# Shell and large-deflection references with the hinge model, at the tolerance it reaches on the
# stated mesh (the hinge model's effective Poisson ratio -1/3 limits the others: see
# docs/VERIFICATION.md). Pinched cylinder (octant, three symmetry planes), h = 5: 2 %.
# Cantilever under end shear, h = 0.25, tip deflection at P L^2/EI = 4: 2 %.
solver_case(pinched_cylinder "solver;examples" 0.02 ${EX}/pinched_cylinder.yaml)
solver_case(cantilever_shear "solver;examples" 0.02 ${EX}/cantilever_shear.yaml)

# Symmetry supports: the Scordelis-Lo quarter model (two symmetry planes) and the full roof on
# its own mesh give the same vertical free-edge deflection (1e-3; the meshes differ, and the full
# roof's unstructured mesh is not symmetric, so its u_y at midspan is not exactly zero).
add_test(NAME scordelis_lo_quarter
         COMMAND $<TARGET_FILE:thinshell_exe> ${EX}/scordelis_lo.yaml -mesh_size 1
                 -output ${RUN}/scordelis_lo_quarter)
add_test(NAME scordelis_lo_full
         COMMAND $<TARGET_FILE:thinshell_exe> ${EX}/scordelis_lo_full.yaml -model_bending hinge
                 -output ${RUN}/scordelis_lo_full)
foreach(t scordelis_lo_quarter scordelis_lo_full)
  set_tests_properties(${t} PROPERTIES TIMEOUT 300 LABELS solver FIXTURES_SETUP ${t})
endforeach()
add_test(NAME scordelis_lo_symmetry
         COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/compare_probe.py
                 ${RUN}/scordelis_lo_quarter ${RUN}/scordelis_lo_full free_mid z 1e-3)
set_tests_properties(scordelis_lo_symmetry PROPERTIES TIMEOUT 60 LABELS solver
                     FIXTURES_REQUIRED "scordelis_lo_quarter;scordelis_lo_full")

# Roll-up to a full circle under an end moment (u_y held: see the example): the tip returns to
# the clamp within 3 % of the strip length.
solver_case(rollup "solver;examples" 0.03 ${EX}/rollup.yaml)

# Slit annular plate under a lifting line force, h = 0.5: w_B at the full load within 4 % of the
# published value (the hinge model reaches -2.9 % there; see docs/VERIFICATION.md).
solver_case(slit_annulus "solver;examples" 0.04 ${EX}/slit_annulus.yaml)
set_tests_properties(slit_annulus PROPERTIES TIMEOUT 600)

# The Scordelis-Lo roof with the mid-edge model (the full roof: symmetry planes are not yet
# supported by it), h = 1: within 3 % of 0.3006 (the hinge model stalls about 10 % stiff).
solver_case(scordelis_lo_full_midedge solver 0.03 ${EX}/scordelis_lo_full.yaml)
