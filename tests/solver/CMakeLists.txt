# Assembly and solver tests (MPI, PETSc main), run on 1 and 2 ranks.
add_executable(test_jacobian test_jacobian.cpp ${PROJECT_SOURCE_DIR}/tests/mpi/main.cpp)
target_link_libraries(test_jacobian PRIVATE thinshell GTest::gtest)
target_compile_definitions(test_jacobian PRIVATE THINSHELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# jacobian_np*: finite-difference checks, exact preallocation, symmetry; assembly_plan_np*: the
# Jacobian's assembly plan against a MatSetValues reference assembly (1e-14), its replay, and a
# changed sequence of elements recorded again.
foreach(np 1 2)
  add_test(NAME jacobian_np${np} COMMAND ${THINSHELL_MPIEXEC} -n ${np} $<TARGET_FILE:test_jacobian>
                                         --gtest_filter=-*AssemblyPlan*)
  add_test(NAME assembly_plan_np${np}
           COMMAND ${THINSHELL_MPIEXEC} -n ${np} $<TARGET_FILE:test_jacobian>
                   --gtest_filter=*AssemblyPlan*)
  set_tests_properties(jacobian_np${np} assembly_plan_np${np} PROPERTIES TIMEOUT 300
                       LABELS solver PROCESSORS ${np})
endforeach()

# The plate examples as verification tests: within 1 % of the analytic center deflection
# (mesh size 1/64 as in the examples), through the nonlinear path, through -model_linear and
# with the mid-edge and morley bending models, and the same answer on 1 and 2 ranks (morley:
# the edge rotations too, rank-independent in the file's canonical edge order).
set(RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CHECK_REF ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.py)
set(CHECK_OUT ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_output.py)
foreach(plate plate_simply_supported plate_clamped)
  foreach(variant nonlinear linear midedge morley)
    set(extra_args "")
    if(variant STREQUAL linear)
      set(extra_args -model_linear)
    elseif(variant STREQUAL midedge OR variant STREQUAL morley)
      set(extra_args -model_bending ${variant})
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

# The Scordelis-Lo roof with the mid-edge model on the full roof, h = 1: within 3 % of 0.3006
# (the hinge model stalls about 10 % stiff).
solver_case(scordelis_lo_full_midedge solver 0.03 ${EX}/scordelis_lo_full.yaml)

# The morley model (edge rotations as unknowns) against the references of BENCHMARKS.md within
# 1 %, on the examples' meshes, including answers that depend on nu (shells, free edges).
# Measured (docs/VERIFICATION.md): Scordelis-Lo quarter h = 0.5 -0.28 %, pinched hemisphere
# quarter h = 0.25 -0.13 %, pinched cylinder octant h = 2.5 +0.74 %, cantilever under end shear
# h = 0.25 +0.03 %, quarter roll-up -0.07 %, clamped disk +0.27 %, point-loaded disk +0.81 %.
set(MORLEY -model_bending morley)
solver_case(scordelis_lo_morley "solver;morley" 0.01 ${EX}/scordelis_lo.yaml ${MORLEY})
solver_case(pinched_hemisphere_morley "solver;morley" 0.01 ${EX}/pinched_hemisphere.yaml ${MORLEY})
solver_case(pinched_cylinder_morley "solver;morley" 0.01 ${EX}/pinched_cylinder.yaml ${MORLEY}
            -mesh_size 2.5)
solver_case(cantilever_shear_morley "solver;morley" 0.01 ${EX}/cantilever_shear.yaml ${MORLEY})
# The quarter roll-up with u_y held, as the full roll-up example does: left free, the strip's tip
# drifts sideways (u_y ~ -0.7 to -0.9) and twists with every bending model on this unstructured
# mesh, which costs 1 % (hinge) to 4 % (morley) of w_tip; held, morley is at -0.07 %.
solver_case(rollup_quarter_morley "solver;morley" 0.01 ${CMAKE_CURRENT_SOURCE_DIR}/cases/rollup_quarter.yaml
            ${MORLEY} -bc_fix_y strip)
solver_case(disk_clamped_morley "solver;morley" 0.01 ${EX}/disk_clamped.yaml ${MORLEY})
solver_case(disk_clamped_point_morley "solver;morley" 0.01 ${EX}/disk_clamped_point.yaml ${MORLEY})
# Large deflection with morley: the full roll-up (tip back at the clamp: 1e-4 of the length) and
# the slit annular plate at h = 0.5 (-1.1 %; the hinge model -2.9 %; 1.5 % as the CI time allows:
# about 25 s on one core).
solver_case(rollup_morley "solver;morley" 0.01 ${EX}/rollup.yaml ${MORLEY})
solver_case(slit_annulus_morley "solver;morley" 0.015 ${EX}/slit_annulus.yaml ${MORLEY})
set_tests_properties(slit_annulus_morley PROPERTIES TIMEOUT 600)
# The mid-edge model with the quarter model's two symmetry planes (mirrored flaps): -0.69 %.
solver_case(scordelis_lo_midedge "solver;morley" 0.01 ${EX}/scordelis_lo.yaml
            -model_bending midedge)

# Structured meshes (meshes/square_structured.geo, n = 64, meshed by the gmsh CLI): the morley
# model within 1 % on every diagonal pattern (measured SS +0.08/+0.08/+0.07 %, clamped
# +0.55/+0.53/+0.53 % for patterns 0/1/2), where the hinge model is 6 to 57 % off and the
# averaged mid-edge model fails on alternating diagonals (-40 % SS, -23 % clamped).
find_program(GMSH_EXE gmsh)
if(GMSH_EXE)
  file(MAKE_DIRECTORY ${RUN}) # gmsh writes its .msh there before any thinshell run creates it
  foreach(pattern 0 1 2)
    set(msh ${RUN}/square_structured_n64_p${pattern}.msh)
    add_test(NAME mesh_structured_p${pattern}
             COMMAND ${GMSH_EXE} -2 ${PROJECT_SOURCE_DIR}/meshes/square_structured.geo
                     -setnumber n 64 -setnumber pattern ${pattern} -o ${msh})
    set_tests_properties(mesh_structured_p${pattern} PROPERTIES TIMEOUT 120 LABELS "solver;morley"
                         FIXTURES_SETUP mesh_structured_p${pattern})
    foreach(plate plate_simply_supported plate_clamped)
      set(name ${plate}_structured_p${pattern}_morley)
      solver_case(${name} "solver;morley" 0.01 ${EX}/${plate}.yaml -mesh_file ${msh} ${MORLEY})
      set_tests_properties(${name} PROPERTIES FIXTURES_REQUIRED mesh_structured_p${pattern})
    endforeach()
  endforeach()
endif()
