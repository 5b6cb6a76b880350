# Assembly and solver tests (MPI, PETSc main), run on 1 and 2 ranks.
add_executable(test_jacobian test_jacobian.cpp ${PROJECT_SOURCE_DIR}/tests/mpi/main.cpp)
target_link_libraries(test_jacobian PRIVATE thinshell GTest::gtest)
target_compile_definitions(test_jacobian PRIVATE THINSHELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# jacobian_np*: finite-difference checks, exact preallocation, symmetry; assembly_plan_np*: the
# Jacobian's assembly plan against a MatSetValues reference assembly (1e-14), its replay, and a
# changed sequence of elements recorded again.
# (thinshell_test(), here and below: tests/cmake/ThinshellTest.cmake.)
foreach(np 1 2)
  thinshell_test(jacobian_np${np} NP ${np} PROGRAM $<TARGET_FILE:test_jacobian>
                 ARGS --gtest_filter=-*AssemblyPlan* LABELS solver TIMEOUT 300)
  thinshell_test(assembly_plan_np${np} NP ${np} PROGRAM $<TARGET_FILE:test_jacobian>
                 ARGS --gtest_filter=*AssemblyPlan* LABELS solver TIMEOUT 300)
endforeach()

# The plate examples as verification tests: within 1 % of the analytic center deflection
# (mesh size 1/64 as in the examples), with the examples' (and the default) morley model through
# the nonlinear path and through -model_linear, and with the hinge and mid-edge bending models,
# and the same answer on 1 and 2 ranks (morley: the edge rotations too, rank-independent in the
# file's canonical edge order).
set(RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CHECK_REF ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_reference.py)
set(CHECK_OUT ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_output.py)
# Reactions plus loads vanish to 1e-8 of the load at every step (src/assembly/reactions.cpp).
set(CHECK_EQ ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_equilibrium.py)
set(CHECK_DRIFT ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_drift.py)
# A case file's reference is for the case as written: a load changed on the command line leaves
# it uncompared (summary.json without reference_*), unless -reference_value comes with it (twice
# the load: twice the case's value, met within 5 % at h = 0.05: +3.6 %); another mesh size and two load steps keep it.
thinshell_test(reference_changed_case
  ARGS ${PROJECT_SOURCE_DIR}/examples/plate_clamped.yaml -mesh_size 0.1 -load_pressure 2e-4
  OUTPUT ${RUN}/reference_changed_case LABELS solver TIMEOUT 60
  MATCH "probe center: u_z = [^\n]*. not compared with the case file's reference 1.26532e-06: it is for the case as written, which -load_pressure changes"
  REJECT "relative error"
  CHECK reference ${CHECK_REF} ${RUN}/reference_changed_case --none)
thinshell_test(reference_changed_case_given
  ARGS ${PROJECT_SOURCE_DIR}/examples/plate_clamped.yaml -mesh_size 0.05 -load_pressure 2e-4
       -reference_value 2.53064e-06
  OUTPUT ${RUN}/reference_changed_case_given LABELS solver TIMEOUT 60
  MATCH "probe center: u_z = [^\n]*, reference 2.53064e-06 [^\n]*relative error [-+]"
  CHECK reference ${CHECK_REF} ${RUN}/reference_changed_case_given 0.05)
thinshell_test(reference_same_case
  ARGS ${PROJECT_SOURCE_DIR}/examples/plate_clamped.yaml -mesh_size 0.1 -load_steps 2
  OUTPUT ${RUN}/reference_same_case LABELS solver TIMEOUT 60
  MATCH "probe center: u_z = [^\n]*, reference 1.26532e-06 [^\n]*relative error [-+]"
  REJECT "not compared")

foreach(plate plate_simply_supported plate_clamped)
  foreach(variant morley linear hinge midedge)
    set(extra_args "")
    if(variant STREQUAL linear)
      set(extra_args -model_linear)
    elseif(variant STREQUAL hinge OR variant STREQUAL midedge)
      set(extra_args -model_bending ${variant})
    endif()
    foreach(np 1 2)
      set(name ${plate}_${variant}_np${np})
      # Straight held edges, a pressure, a near-equilateral mesh: no warning with any model.
      thinshell_test(${name} NP ${np}
                     ARGS ${PROJECT_SOURCE_DIR}/examples/${plate}.yaml ${extra_args}
                     OUTPUT ${RUN}/${name} LABELS solver examples TIMEOUT 300 WARNINGS
                     CHECK_TIMEOUT 120
                     CHECK reference ${CHECK_REF} ${RUN}/${name} 0.01
                     CHECK output ${CHECK_OUT} ${RUN}/${name}
                     CHECK equilibrium ${CHECK_EQ} ${RUN}/${name} 1e-8)
    endforeach()
    thinshell_test(${plate}_${variant}_ranks_agree
                   COMMAND ${CHECK_OUT} ${RUN}/${plate}_${variant}_np1
                           --compare ${RUN}/${plate}_${variant}_np2 --rtol 1e-9
                   LABELS solver examples TIMEOUT 120
                   REQUIRES ${plate}_${variant}_np1 ${plate}_${variant}_np2)
  endforeach()
endforeach()

# solver_case(NAME LABELS TOLERANCE ARGS thinshell arguments... [more thinshell_test keywords]):
# thinshell (one process) into ${RUN}/NAME, then check its reference probe within TOLERANCE
# (relative) as NAME_reference and its equilibrium as NAME_equilibrium; a CHECK of the call's
# own comes last.
# Model advice on these runs (WARNINGS): the warnings each should give, and no other
# (tests/advice has the cases made to trigger each). The linear shells' deflection exceeds t/10
# (Scordelis-Lo w = 1.3 t, hemisphere 2.4 t: their benchmarks are the linear answers; the
# nonlinear path gives 16 % and 0.6 % less); the hinge model is warned where nu matters (free
# edges); morley nowhere else.
function(solver_case name labels tol)
  thinshell_test(${name} OUTPUT ${RUN}/${name} LABELS ${labels} TIMEOUT 300 ${ARGN}
                 CHECK reference ${CHECK_REF} ${RUN}/${name} ${tol}
                 CHECK equilibrium ${CHECK_EQ} ${RUN}/${name} 1e-8)
endfunction()

# A tube under internal pressure between two parallel symmetry planes, where the pressure has no
# volume potential (src/model/loads.cpp): the membrane closed form within 1 % at h = R/30, on 1
# and 2 ranks (the potential from an origin on one plane put the crown at -4 times the answer).
foreach(np 1 2)
  solver_case(tube_two_planes_np${np} solver 0.01 NP ${np}
              ARGS ${CMAKE_CURRENT_SOURCE_DIR}/cases/tube_two_planes.yaml)
endforeach()

# Reactions per support group (issue 12): a plate under pressure q = 1e-4 held by four groups in
# different ways (clamped, pinned, u_z only, and u_x only on a group that also has u_z held):
# the corners belong to two groups each (each group reports them, so the groups' sum counts
# them twice, the total once). The reactions balance the load to 1e-8 on 1 and 2 ranks, and the
# load's total is q a^2 along z (the deflection is tiny: the normals barely turn).
foreach(np 1 2)
  set(name equilibrium_groups_np${np})
  thinshell_test(${name} NP ${np}
    ARGS ${PROJECT_SOURCE_DIR}/examples/plate_clamped.yaml -bc_clamped left -bc_pinned right
         -bc_fix_z top,bottom -bc_fix_x bottom
    OUTPUT ${RUN}/${name} LABELS solver TIMEOUT 300
    CHECK check ${CHECK_EQ} ${RUN}/${name} 1e-8 --groups left,right,top,bottom
                --load-force 0,0,1e-4)
endforeach()

# A follower pressure without a potential (a free boundary): the energy is null with a note in
# summary.json ("energy n/a" on the step line), and the reactions balance the pressure's force
# on the deformed surface; on 1 and 2 ranks.
foreach(np 1 2)
  set(name follower_pressure_np${np})
  thinshell_test(${name} NP ${np} ARGS ${CMAKE_CURRENT_SOURCE_DIR}/cases/follower_pressure.yaml
    OUTPUT ${RUN}/${name} LABELS solver TIMEOUT 300
    PROPERTIES PASS_REGULAR_EXPRESSION "energy n/a \\(follower load without a potential\\)"
    CHECK check ${CHECK_EQ} ${RUN}/${name} 1e-8 --groups left --no-energy)
endforeach()
set(EX ${PROJECT_SOURCE_DIR}/examples)

# The thinnest plate of the stability range converges with the default tolerances (and the
# default morley model: +0.06 %, as at t/a = 1e-2).
solver_case(thin_plate_1e-5 solver 0.01 ARGS ${CMAKE_CURRENT_SOURCE_DIR}/cases/thin_plate_1e-5.yaml
            WARNINGS)

# Large rotations under a moment load: a quarter of the roll-up, against the elastica (3 %;
# the hinge model is +1.5 % there), u_y free: the tip stays in the x-z plane (|u_y| below 0.5 %
# of w_tip at every step; it is 0.12 %, and was 9.5 % before the moment's axis followed the
# edge).
solver_case(rollup_quarter solver 0.03 ARGS ${CMAKE_CURRENT_SOURCE_DIR}/cases/rollup_quarter.yaml
            WARNINGS hinge_nu_free_edge
            CHECK drift ${CHECK_DRIFT} ${RUN}/rollup_quarter tip 0.005)

# Shell and large-deflection references with the hinge model, at the tolerance it reaches on the
# stated mesh (the hinge model's effective Poisson ratio -1/3 limits the others: see
# docs/VERIFICATION.md). Pinched cylinder (octant, three symmetry planes), h = 5: 2 %.
# Cantilever under end shear, h = 0.25, tip deflection at P L^2/EI = 4: 2 %.
set(HINGE -model_bending hinge)
# ... and the model advice says why (the cylinder is curved, the strip has free edges).
solver_case(pinched_cylinder "solver;examples" 0.02 ARGS ${EX}/pinched_cylinder.yaml ${HINGE}
            WARNINGS hinge_nu_curved)
solver_case(cantilever_shear "solver;examples" 0.02 ARGS ${EX}/cantilever_shear.yaml ${HINGE}
            WARNINGS hinge_nu_free_edge)

# Symmetry supports: the Scordelis-Lo quarter model (two symmetry planes) and the full roof on
# its own mesh give the same vertical free-edge deflection (1e-3; the meshes differ, and the full
# roof's unstructured mesh is not symmetric, so its u_y at midspan is not exactly zero). The
# hinge model's boundary hinges at h = 1 (measured 3e-5 apart), the morley model's fixed edge
# rotations at h = 0.5 (2e-5 apart; at h = 1 its discretization error leaves 5e-4).
foreach(model hinge morley)
  if(model STREQUAL hinge)
    set(size 1)
  else()
    set(size 0.5)
  endif()
  thinshell_test(scordelis_lo_quarter_${model}
                 ARGS ${EX}/scordelis_lo.yaml -mesh_size ${size} -model_bending ${model}
                 OUTPUT ${RUN}/scordelis_lo_quarter_${model} LABELS solver TIMEOUT 300
                 FIXTURE scordelis_lo_quarter_${model})
  thinshell_test(scordelis_lo_full_${model}
                 ARGS ${EX}/scordelis_lo_full.yaml -mesh_size ${size} -model_bending ${model}
                 OUTPUT ${RUN}/scordelis_lo_full_${model} LABELS solver TIMEOUT 300
                 FIXTURE scordelis_lo_full_${model})
  thinshell_test(scordelis_lo_symmetry_${model}
                 COMMAND ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/compare_probe.py
                         ${RUN}/scordelis_lo_quarter_${model} ${RUN}/scordelis_lo_full_${model}
                         free_mid z 1e-3
                 LABELS solver TIMEOUT 60
                 REQUIRES scordelis_lo_quarter_${model} scordelis_lo_full_${model})
endforeach()

# Roll-up to a full circle under an end moment (u_y held: see the example): the tip returns to
# the clamp within 3 % of the strip length.
solver_case(rollup "solver;examples" 0.03 ARGS ${EX}/rollup.yaml ${HINGE}
            WARNINGS hinge_nu_free_edge)

# Slit annular plate under a lifting line force, h = 0.5: w_B at the full load within 4 % of the
# published value (the hinge model reaches -2.9 % there; see docs/VERIFICATION.md).
solver_case(slit_annulus "solver;examples" 0.04 ARGS ${EX}/slit_annulus.yaml ${HINGE}
            TIMEOUT 600 WARNINGS hinge_nu_free_edge)

# The Scordelis-Lo roof with the mid-edge model on the full roof, h = 1: within 3 % of 0.3006
# (the hinge model stalls about 10 % stiff).
solver_case(scordelis_lo_full_midedge solver 0.03 ARGS ${EX}/scordelis_lo_full.yaml
            -model_bending midedge WARNINGS linear_large_deflection)

# The morley model (edge rotations as unknowns; the default, and the examples' model) against
# the references of docs/benchmarks.md (sections 2 and 3: the shells, large deflection) within
# 1 %, on the examples' meshes, including answers that depend on nu (shells, free edges).
# Measured (docs/VERIFICATION.md; (computed - reference)/|reference|): Scordelis-Lo quarter
# h = 0.5 +0.28 %, pinched hemisphere quarter h = 0.25 -0.13 %, pinched cylinder octant h = 2.5
# -0.74 %, cantilever under end shear h = 0.25 +0.03 %, quarter roll-up +0.009 % (u_y free).
# The disks (clamped +0.27 %, point-loaded +0.81 %) are the verification tests disk_clamped*_np1.
set(MORLEY -model_bending morley)
solver_case(scordelis_lo_morley "solver;morley" 0.01 ARGS ${EX}/scordelis_lo.yaml ${MORLEY}
            WARNINGS linear_large_deflection)
# -model_linear reports the energy of the linear model: -f.u/2 of the two point loads (about
# -0.0935), not the nonlinear energy at the linear solution (+0.90).
solver_case(pinched_hemisphere_morley "solver;morley" 0.01
            ARGS ${EX}/pinched_hemisphere.yaml ${MORLEY} WARNINGS linear_large_deflection
            CHECK energy ${CHECK_EQ} ${RUN}/pinched_hemisphere_morley 1e-8
                         --work-energy load_x=1,0,0 load_y=0,-1,0)
solver_case(pinched_cylinder_morley "solver;morley" 0.01 ARGS ${EX}/pinched_cylinder.yaml ${MORLEY}
            -mesh_size 2.5 WARNINGS)
solver_case(cantilever_shear_morley "solver;morley" 0.01 ARGS ${EX}/cantilever_shear.yaml ${MORLEY}
            WARNINGS)
# The quarter roll-up with u_y free: the follower moment turns the tip about its edge (its wing
# offset normal to the edge), so the tip does not drift sideways (u_y ~ 1e-5; before, the moment
# had a torque of 0.6 M about the strip's axis: u_y -0.9, w_tip -3.8 %); w_tip +0.009 %.
solver_case(rollup_quarter_morley "solver;morley" 0.001
            ARGS ${CMAKE_CURRENT_SOURCE_DIR}/cases/rollup_quarter.yaml ${MORLEY} WARNINGS
            CHECK drift ${CHECK_DRIFT} ${RUN}/rollup_quarter_morley tip 1e-3)
# Large deflection with morley: the full roll-up (tip back at the clamp: 1e-4 of the length) and
# the slit annular plate at h = 0.5 (-1.1 %; the hinge model -2.9 %; 1.5 % as the CI time allows:
# about 25 s on one core).
solver_case(rollup_morley "solver;morley" 0.01 ARGS ${EX}/rollup.yaml ${MORLEY} WARNINGS)
solver_case(slit_annulus_morley "solver;morley" 0.015 ARGS ${EX}/slit_annulus.yaml ${MORLEY}
            TIMEOUT 600 WARNINGS)
# The mid-edge model with the quarter model's two symmetry planes (mirrored flaps): +0.69 %.
solver_case(scordelis_lo_midedge "solver;morley" 0.01 ARGS ${EX}/scordelis_lo.yaml
            -model_bending midedge WARNINGS linear_large_deflection)

# Structured meshes (meshes/square_structured.geo, n = 64, meshed by the gmsh CLI): the morley
# model within 1 % on every diagonal pattern (measured SS +0.08/+0.08/+0.07 %, clamped
# +0.55/+0.53/+0.53 % for patterns 0/1/2), where the hinge model is 6 to 57 % off and the
# averaged mid-edge model fails on alternating diagonals (-40 % SS, -23 % clamped).
find_program(GMSH_EXE gmsh)
if(GMSH_EXE)
  file(MAKE_DIRECTORY ${RUN}) # gmsh writes its .msh there before any thinshell run creates it
  foreach(pattern 0 1 2)
    set(msh ${RUN}/square_structured_n64_p${pattern}.msh)
    thinshell_test(mesh_structured_p${pattern}
                   COMMAND ${GMSH_EXE} -2 ${PROJECT_SOURCE_DIR}/meshes/square_structured.geo
                           -setnumber n 64 -setnumber pattern ${pattern} -o ${msh}
                   LABELS solver morley TIMEOUT 120 FIXTURE mesh_structured_p${pattern})
    foreach(plate plate_simply_supported plate_clamped)
      set(name ${plate}_structured_p${pattern}_morley)
      solver_case(${name} "solver;morley" 0.01 ARGS ${EX}/${plate}.yaml -mesh_file ${msh} ${MORLEY}
                  REQUIRES mesh_structured_p${pattern} WARNINGS)
    endforeach()
  endforeach()
endif()

# Stress resultants (docs/guide/resultants.md). The bending moment of the square plates with the
# morley model (nu = 0.3, q a^2 = 1e-4), from the probes' "moment" (the triangle under the point),
# at the examples' mesh h = a/64: within MOMENT_TOL of Timoshenko's tabulated values (simply
# supported M_x = M_y = 0.0479 q a^2 at the center, the example's morley run above; clamped
# 0.0231 q a^2 at the center, -0.0513 q a^2 at the middle of an edge), and converging: the
# largest error of the triangles around the point against the exact series (plate_series.py:
# 0.0478864, 0.0229051, -0.0513337) is smaller than at h = a/32. Measured: simply supported
# center -0.07 % (exact -0.04 %); clamped center -0.84 % (exact +0.00 %: Timoshenko's 0.0231 is
# 0.85 % above the series value), edge -0.09 % (exact -0.15 %).
set(MOMENT_TOL 0.03)
set(CHECK_M ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_moments.py)
set(EDGE_PROBE -probe center,edge -probe_edge 0,0.5,0)
set(RESULTANTS LABELS solver resultants)
thinshell_test(moments_ss_h32 ARGS ${EX}/plate_simply_supported.yaml ${MORLEY} -mesh_size 0.03125
               OUTPUT ${RUN}/moments_ss_h32 ${RESULTANTS} TIMEOUT 300 FIXTURE moments_ss_h32)
foreach(h 32 64)
  if(h EQUAL 32)
    set(size 0.03125)
  else()
    set(size 0.015625)
  endif()
  thinshell_test(moments_clamped_h${h}
                 ARGS ${EX}/plate_clamped.yaml ${MORLEY} -mesh_size ${size} ${EDGE_PROBE}
                 OUTPUT ${RUN}/moments_clamped_h${h} ${RESULTANTS} TIMEOUT 300
                 FIXTURE moments_clamped_h${h})
endforeach()
foreach(comp xx yy)
  thinshell_test(moments_ss_center_${comp}
                 COMMAND ${CHECK_M} ${RUN}/plate_simply_supported_morley_np1 ${RUN}/moments_ss_h32
                         center ${comp} simply_supported 0.3 1e-4 0.0479 ${MOMENT_TOL}
                 ${RESULTANTS} TIMEOUT 120
                 REQUIRES plate_simply_supported_morley_np1 moments_ss_h32)
endforeach()
thinshell_test(moments_clamped_center
               COMMAND ${CHECK_M} ${RUN}/moments_clamped_h64 ${RUN}/moments_clamped_h32 center xx
                       clamped 0.3 1e-4 0.0231 ${MOMENT_TOL}
               ${RESULTANTS} TIMEOUT 120 REQUIRES moments_clamped_h32 moments_clamped_h64)
thinshell_test(moments_clamped_edge
               COMMAND ${CHECK_M} ${RUN}/moments_clamped_h64 ${RUN}/moments_clamped_h32 edge xx
                       clamped 0.3 1e-4 -0.0513 ${MOMENT_TOL}
               ${RESULTANTS} TIMEOUT 120 REQUIRES moments_clamped_h32 moments_clamped_h64)
thinshell_test(moments_clamped_output COMMAND ${CHECK_OUT} ${RUN}/moments_clamped_h64
               ${RESULTANTS} TIMEOUT 120 REQUIRES moments_clamped_h64)

# The membrane force of a plate in uniform biaxial tension, exact (1e-10) with the StVK membrane
# (Cauchy force per deformed length at strains of 5 %) and the small-strain one (t S).
foreach(membrane stvk linear)
  set(name tension_${membrane})
  thinshell_test(${name}
    ARGS ${CMAKE_CURRENT_SOURCE_DIR}/cases/tension.yaml -model_membrane ${membrane}
    OUTPUT ${RUN}/${name} ${RESULTANTS} TIMEOUT 300
    CHECK exact ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_tension.py
                ${RUN}/${name} 1e4 0.3 0.01 5 2 ${membrane}
    CHECK output ${CHECK_OUT} ${RUN}/${name})
endforeach()

# -output_resultants false: no fields in the files, the probes still report them.
thinshell_test(tension_no_fields
  ARGS ${CMAKE_CURRENT_SOURCE_DIR}/cases/tension.yaml -output_resultants false
  OUTPUT ${RUN}/tension_no_fields ${RESULTANTS} TIMEOUT 300
  CHECK output ${CHECK_OUT} ${RUN}/tension_no_fields
  CHECK absent ${THINSHELL_PYTHON} -c
               "import h5py, json, sys; f = h5py.File(sys.argv[1] + '/solution.h5', 'r'); s = json.load(open(sys.argv[1] + '/summary.json')); sys.exit('moment' in f['/steps/0'] or 'moment' not in s['steps'][0]['probes']['inside'])"
               ${RUN}/tension_no_fields)

# tools/check_output.py rejects broken stress resultants and edge rotations of a morley run.
thinshell_test(resultants_check_detects_errors
               COMMAND ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tests/io/check_detects_errors.py
                       ${PROJECT_SOURCE_DIR}/tools/check_output.py
                       ${RUN}/plate_simply_supported_morley_np1 ${RUN}/resultants_broken
                       --resultants
               ${RESULTANTS} io TIMEOUT 300 REQUIRES plate_simply_supported_morley_np1)

# ParaView itself, where it is installed: its XDMF reader sees the resultants and the morley
# edge rotations of a 2-rank run (cell arrays identical to solution.h5).
if(THINSHELL_PVBATCH)
  thinshell_test(resultants_paraview
                 COMMAND ${THINSHELL_PVBATCH} --force-offscreen-rendering
                         ${PROJECT_SOURCE_DIR}/tests/io/paraview_check.py
                         ${RUN}/plate_simply_supported_morley_np2
                 LABELS io resultants TIMEOUT 120 REQUIRES plate_simply_supported_morley_np2)
endif()

# The linear-solver paths (docs/guide/solvers.md, section "Linear solvers";
# src/solver/linear_solver.cpp) give the answer of MUMPS LU (the reference: -solver direct with
# LU forced through the PETSc options) to 1e-8, on a plate and a shell, hinge and morley, on 1
# and 2 ranks: `direct` (MUMPS Cholesky, the factor reused under GMRES across Newton iterations),
# `iterative` (CG + BoomerAMG with the rigid-body modes, Eisenstat-Walker), `auto` and `bddc`
# (CG + PCBDDC on the subdomain matrix of each rank's own elements), through the nonlinear path.
# Newton is run to 1e-12 so that the comparison sees the solvers, not the tolerance (at the default 1e-8 two paths differ by up to the Newton
# tolerance). Each run is also checked for equilibrium (reactions balance the loads to 1e-8).
set(SOLVER_LU -solver direct -ksp_type preonly -pc_type lu -pc_factor_mat_solver_type mumps)
set(SOLVER_TIGHT -snes_rtol 1e-12)
set(SOLVERS LABELS solver solvers)
foreach(scene plate shell)
  if(scene STREQUAL "plate")
    # w = 1.3 t: nonlinear, 4-6 Newton iterations per step (factor reuse and EW at work).
    set(scene_args ${EX}/plate_clamped.yaml -mesh_size 0.04 -load_pressure 1 -load_steps 2)
  else()
    set(scene_args ${EX}/scordelis_lo.yaml -mesh_size 1.5 -model_linear false -load_steps 2)
  endif()
  foreach(model hinge morley)
    foreach(np 1 2)
      foreach(path lu direct iterative auto bddc)
        set(name solver_${scene}_${model}_${path}_np${np})
        if(path STREQUAL "lu")
          set(path_args ${SOLVER_LU})
        else()
          set(path_args -solver ${path})
        endif()
        set(checks "")
        if(path STREQUAL "iterative")
          set(checks CHECK equilibrium ${CHECK_EQ} ${RUN}/${name} 1e-8)
        endif()
        thinshell_test(${name} NP ${np}
                       ARGS ${scene_args} -model_bending ${model} ${SOLVER_TIGHT} ${path_args}
                       OUTPUT ${RUN}/${name} ${SOLVERS} TIMEOUT 300 FIXTURE ${name} ${checks})
        if(NOT path STREQUAL "lu")
          set(ref solver_${scene}_${model}_lu_np1)
          thinshell_test(${name}_same_as_lu
                         COMMAND ${CHECK_OUT} ${RUN}/${ref} --compare ${RUN}/${name} --rtol 1e-8
                         ${SOLVERS} TIMEOUT 120 REQUIRES ${ref} ${name})
        endif()
      endforeach()
    endforeach()
    # bddc on 3 ranks: subdomains that meet at cross points (primal vertices of their own).
    set(name solver_${scene}_${model}_bddc_np3)
    thinshell_test(${name} NP 3
                   ARGS ${scene_args} -model_bending ${model} ${SOLVER_TIGHT} -solver bddc
                   OUTPUT ${RUN}/${name} ${SOLVERS} TIMEOUT 300 FIXTURE ${name})
    set(ref solver_${scene}_${model}_lu_np1)
    thinshell_test(${name}_same_as_lu
                   COMMAND ${CHECK_OUT} ${RUN}/${ref} --compare ${RUN}/${name} --rtol 1e-8
                   ${SOLVERS} TIMEOUT 120 REQUIRES ${ref} ${name})
  endforeach()
endforeach()

# bddc against the shell's thickness: Scordelis-Lo (linear) at t/R = 1e-2, 1e-4 and 1e-5 on 2
# ranks, hinge (h = 0.35) and morley (h = 0.5). Each answer is the direct path's to 1e-8 (1e-6 at
# t/R = 1e-5, where the conditioning of the problem is the limit: MUMPS LU on 1 and on 2 ranks
# differ by 3e-8 in the hinge model's probe), and the CG iterations a solve at t/R = 1e-4 are at
# most twice those at 1e-2 (the scale issue's target).
# Before the subdomain matrices held the neighbour triangles' membranes (src/assembly/
# subdomains.cpp) the iterations grew 4.1x (hinge, 34 -> 141) and 4.5x (morley, 51 -> 227).
set(CHECK_GROWTH ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_iteration_growth.py)
foreach(model hinge morley)
  if(model STREQUAL "hinge")
    set(h 0.35)
  else()
    set(h 0.5)
  endif()
  foreach(thick 2.5e-1 2.5e-3 2.5e-4)
    foreach(path direct bddc)
      set(name roof_thickness_${model}_t${thick}_${path}_np2)
      thinshell_test(${name} NP 2
                     ARGS ${EX}/scordelis_lo.yaml -mesh_size ${h} -model_bending ${model}
                          -material_thickness ${thick} -solver ${path}
                     OUTPUT ${RUN}/${name} ${SOLVERS} TIMEOUT 300 FIXTURE ${name})
    endforeach()
    set(ref roof_thickness_${model}_t${thick}_direct_np2)
    set(name roof_thickness_${model}_t${thick}_bddc_np2)
    if(thick STREQUAL "2.5e-4")
      set(tol 1e-6)
    else()
      set(tol 1e-8)
    endif()
    thinshell_test(${name}_same_as_direct
                   COMMAND ${CHECK_OUT} ${RUN}/${ref} --compare ${RUN}/${name} --rtol ${tol}
                   ${SOLVERS} TIMEOUT 120 REQUIRES ${ref} ${name})
  endforeach()
  set(thin roof_thickness_${model}_t2.5e-3_bddc_np2)
  set(thick roof_thickness_${model}_t2.5e-1_bddc_np2)
  thinshell_test(roof_thickness_${model}_bddc_iterations
                 COMMAND ${CHECK_GROWTH} ${RUN}/${thick} ${RUN}/${thin} --max-ratio 2
                 ${SOLVERS} TIMEOUT 60 REQUIRES ${thick} ${thin})
endforeach()

# PETSc's options take over from the policy: a Krylov method the user names keeps PETSc's norm
# and side (-ksp_type cg was an error against the factor reuse's right-preconditioned GMRES).
foreach(user cg_hypre cg_bddc)
  set(name solver_plate_hinge_user_${user}_np2)
  if(user STREQUAL "cg_hypre")
    set(user_args -ksp_type cg -pc_type hypre -ksp_rtol 1e-12)
  else()
    set(user_args -ksp_type cg -pc_type bddc -ksp_rtol 1e-12)
  endif()
  thinshell_test(${name} NP 2
                 ARGS ${EX}/plate_clamped.yaml -mesh_size 0.04 -load_pressure 1 -load_steps 2
                      -model_bending hinge ${SOLVER_TIGHT} ${user_args}
                 OUTPUT ${RUN}/${name} ${SOLVERS} TIMEOUT 300 FIXTURE ${name})
  thinshell_test(${name}_same_as_lu
                 COMMAND ${CHECK_OUT} ${RUN}/solver_plate_hinge_lu_np1 --compare ${RUN}/${name}
                         --rtol 1e-8
                 ${SOLVERS} TIMEOUT 120 REQUIRES solver_plate_hinge_lu_np1 ${name})
endforeach()

# Preconditioner reuse on the iterative path (-solver_pc_reuse): the multigrid setup of a load
# step's first Newton iteration is kept while the solves converge as fast per iteration, and
# renewed when they slow down. A clamped plate at w = 8.6 t in one load step (8 Newton
# iterations; the tangent stiffens as the membrane takes over): with reuse, more than one setup
# and fewer than one per solve; without, one per solve; the same answer to 1e-8.
set(CHECK_SETUPS ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_setups.py)
foreach(reuse on off)
  set(name solver_plate_pc_reuse_${reuse}_np2)
  if(reuse STREQUAL "on")
    set(reuse_arg 1)
  else()
    set(reuse_arg 0)
  endif()
  thinshell_test(${name} NP 2
                 ARGS ${EX}/plate_clamped.yaml -mesh_size 0.02 -load_pressure 300 -load_steps 1
                      -model_bending hinge -solver iterative -solver_pc_reuse ${reuse_arg}
                      ${SOLVER_TIGHT}
                 OUTPUT ${RUN}/${name} ${SOLVERS} TIMEOUT 300
                 CHECK setups ${CHECK_SETUPS} ${RUN}/${name} --reuse ${reuse} --min-setups 2)
endforeach()
# solver_expect(NAME MATCH re ARGS case-file options...): thinshell on 2 ranks (output in
# ${RUN}/NAME), exit 0 and its output matching re.
function(solver_expect name)
  thinshell_test(${name} NP 2 OUTPUT ${RUN}/${name} WORKDIR ${CMAKE_BINARY_DIR} ${SOLVERS}
                 TIMEOUT 300 ${ARGN})
endfunction()
# Inexact Newton on the iterative and bddc paths: every Newton solve's Krylov tolerance is
# Eisenstat-Walker's (PETSc computes it in the KSP's pre-solve, which thinshell's reuse hooks
# replace and must call: until 2026-12-19 they did not, and every solve ran to 1e-8). -info
# prints the tolerance of each Newton iteration; past the first it comes from the residuals.
foreach(path iterative bddc)
  solver_expect(solver_plate_eisenstat_walker_${path}_np2
    MATCH "iter 2, Eisenstat-Walker \\(version 2\\) KSP rtol=.*converged"
    ARGS ${EX}/plate_clamped.yaml -mesh_size 0.05 -load_pressure 300 -load_steps 1
         -model_bending hinge -solver ${path} -info :snes)
endforeach()
# Kelley's safeguard and the round-off floor: asked for a residual below its round-off floor
# (-snes_rtol 1e-15), the last Newton solve ends at half of Newton's target (CONVERGED_ATOL,
# not the far smaller Eisenstat-Walker tolerance), and Newton accepts the floor at the first
# iterate whose residual the linear residual and the quadratic remainder cannot explain
# (CONVERGED_ROUNDOFF; before, one more iteration ended on the negligible update).
solver_expect(solver_plate_kelley_roundoff_iterative_np2
  MATCH "CONVERGED_ATOL.*converged \\(CONVERGED_ROUNDOFF\\)"
  ARGS ${EX}/plate_clamped.yaml -mesh_size 0.05 -model_bending hinge -solver iterative
       -snes_rtol 1e-15 -ksp_converged_reason)
# ... and the accurate solve the round-off test asks for after a loose one is not cut short by
# Kelley's safeguard: the cantilever's step 3 reaches its floor near the target and ends there
# (with the safeguard on that solve too it went on to 31 Newton iterations and the negligible
# update).
# (On the field split, the iterative path with edge unknowns since 2026-12-24, that step ends at
# its floor by the step-length test: 11 Newton iterations.)
solver_expect(solver_cantilever_roundoff_iterative_np2
  MATCH "step 3/8[^\n]*converged \\(CONVERGED_(ROUNDOFF|SNORM_RELATIVE)\\) in 1[0-9] Newton"
  ARGS ${EX}/cantilever_shear.yaml -solver iterative)
# auto from the solve-time model (src/solver/time_model.cpp, fitted to docs/SCALING.md), its
# reason printed with both predictions: the iterative path where it is predicted faster by the
# margin, on the transversely loaded plate for the hinge model with W-cycles (linear, 3.4e5
# unknowns: 0.76x predicted, measured 6.35 against 9.17 s; at 1.7e5 0.84x, measured 0.85x:
# direct, within the margin) and for morley with the field split
# (nonlinear, 2.3e5), and on a shell (Scordelis-Lo, linear, 2.1e5: 0.70x predicted); ...
solver_expect(solver_auto_plate_iterative_np2
  MATCH "linear solver: iterative: cg \\+ hypre[^\n]*predicted solve time direct [^\n]* s, iterative [^\n]* s [^\n]*: iterative\\).*Cycle type W.*converged \\(CONVERGED"
  ARGS ${EX}/plate_clamped.yaml -model_linear -mesh_size 0.0032 -model_bending hinge -ksp_view)
solver_expect(solver_auto_plate_morley_iterative_np2
  MATCH "linear solver: iterative: cg \\+ fieldsplit[^\n]*predicted solve time direct [^\n]*: iterative\\).*converged \\(CONVERGED"
  ARGS ${EX}/plate_clamped.yaml -mesh_size 0.0055)
solver_expect(solver_auto_shell_iterative_np2
  MATCH "linear solver: iterative: cg \\+ fieldsplit[^\n]*predicted solve time direct [^\n]*R/t 9[0-9.]*\\): iterative\\).*converged \\(CONVERGED.*relative error [-+][0-9.]*e-0[45]"
  ARGS ${EX}/scordelis_lo.yaml -mesh_size 0.12)
# ... and the direct path on the same roof ten times thinner (the split's iterations grow with
# R/t: 380 predicted), and where the plate is loaded in its plane (a nonlinear analysis whose
# stability report needs the inertia; small: direct anyway).
solver_expect(solver_auto_thin_shell_direct_np2
  MATCH "linear solver: direct[^\n]*R/t 9[0-9][0-9][.0-9]*\\): direct\\)"
  ARGS ${EX}/scordelis_lo.yaml -mesh_size 0.12 -material_thickness 0.025)
solver_expect(solver_auto_plate_in_plane_direct_np2
  MATCH "linear solver: direct[^\n]*within 80 %\\). predicted solve time [^\n]*: direct\\)"
  ARGS ${EX}/plate_clamped.yaml -model_bending hinge -load_traction 1e-4,0,0)
# (and CG without a divergence test: its true residual rises by up to the square root of the
# condition number first, past PETSc's 1e5 on the 4e6 plate)
foreach(c "plate_clamped|hinge|W" "scordelis_lo|hinge|V")
  string(REPLACE "|" ";" c "${c}")
  list(GET c 0 base)
  list(GET c 1 model)
  list(GET c 2 cycle)
  solver_expect(solver_iterative_cycle_${base}_${model}_np2
    MATCH "divergence=1e\\+50.*Cycle type ${cycle}"
    ARGS ${EX}/${base}.yaml -model_bending ${model} -solver iterative -ksp_view)
endforeach()
# With edge unknowns (morley) the field split: GAMG with the rigid-body modes on the
# displacements (Chebyshev smoothing to 1.2 times its eigenvalue estimate), symmetric SOR on the
# edge rotations; and the loaded cantilever (its stressed tangent made GAMG's default Chebyshev
# bound an indefinite preconditioner) converges on that path.
solver_expect(solver_iterative_split_plate_clamped_morley_np2
  MATCH "divergence=1e\\+50.*field split, symmetric block Gauss-Seidel .u, r, u., residuals from the operator.*split u:.*type: gamg.*transform: .0. 0.1. 0. 1.2.*has attached near null space.*split r:.*type: sor"
  ARGS ${EX}/plate_clamped.yaml -solver iterative -ksp_view)
# thinshell's split sweep (src/solver/split_preconditioner.cpp) is PCFieldSplit's symmetric
# multiplicative composition without its copy of A's rows: on a large-deflection plate (Newton, a
# setup per load step, reuse within it) the same answer to 1e-8 in the same Krylov iterations
# (within 2: the residuals are summed in another order) as PETSc's PCFieldSplit.
foreach(split sweep petsc)
  if(split STREQUAL "petsc")
    set(split_args -pc_fieldsplit_type symmetric_multiplicative)
  else()
    set(split_args)
  endif()
  thinshell_test(solver_split_${split}_np2 NP 2
                 ARGS ${EX}/plate_clamped.yaml -mesh_size 0.03 -load_pressure 300 -load_steps 2
                      -solver iterative ${SOLVER_TIGHT} ${split_args}
                 OUTPUT ${RUN}/solver_split_${split}_np2 ${SOLVERS} TIMEOUT 300
                 FIXTURE solver_split_${split}_np2)
endforeach()
thinshell_test(solver_split_sweep_same_as_fieldsplit
               COMMAND ${CHECK_OUT} ${RUN}/solver_split_sweep_np2
                       --compare ${RUN}/solver_split_petsc_np2 --rtol 1e-8 --krylov-within 2
               ${SOLVERS} TIMEOUT 120
               REQUIRES solver_split_sweep_np2 solver_split_petsc_np2)
# GAMG's Galerkin products are freed after their numeric phase (-mat_product_clear), except
# where the user asks GAMG to reuse its prolongators (which need them on the next setup).
thinshell_test(solver_split_gamg_reuse_interpolation_np2 NP 2
               ARGS ${EX}/plate_clamped.yaml -mesh_size 0.03 -load_pressure 300 -load_steps 2
                    -solver iterative -solver_pc_reuse false
                    -fieldsplit_u_pc_gamg_reuse_interpolation true
               OUTPUT ${RUN}/solver_split_gamg_reuse_interpolation_np2 ${SOLVERS} TIMEOUT 300)
# The split's own options are the user's to change (PETSc options override the policy): each of
# thinshell's defaults there is replaced, none overwritten.
solver_expect(solver_iterative_split_user_options_np2
  MATCH "FieldSplit with ADDITIVE composition.*type: gamg.*transform: .0. 0.1. 0. 1.1.*Split number 1.*type: jacobi"
  ARGS ${EX}/plate_clamped.yaml -solver iterative -ksp_view -pc_fieldsplit_type additive
       -fieldsplit_u_mg_levels_ksp_chebyshev_esteig 0,0.1,0,1.1 -fieldsplit_r_pc_type jacobi)
# The user's -snes_lag_preconditioner replaces thinshell's reuse (PETSc options override the
# policy): lag 1 is a setup per solve.
thinshell_test(solver_plate_user_lag_np2 NP 2
               ARGS ${EX}/plate_clamped.yaml -mesh_size 0.02 -load_pressure 300 -load_steps 1
                    -model_bending hinge -solver iterative -snes_lag_preconditioner 1
               OUTPUT ${RUN}/solver_plate_user_lag_np2 ${SOLVERS} TIMEOUT 300
               CHECK setups ${CHECK_SETUPS} ${RUN}/solver_plate_user_lag_np2 --reuse off)
thinshell_test(solver_plate_pc_reuse_same_answer
               COMMAND ${CHECK_OUT} ${RUN}/solver_plate_pc_reuse_off_np2
                       --compare ${RUN}/solver_plate_pc_reuse_on_np2 --rtol 1e-8
               ${SOLVERS} TIMEOUT 120
               REQUIRES solver_plate_pc_reuse_on_np2 solver_plate_pc_reuse_off_np2)

# The near null space of the iterative path: the rigid-body modes are zero-energy modes of a
# free shell's tangent stiffness, for every bending model.
add_executable(test_near_null_space test_near_null_space.cpp
                                    ${PROJECT_SOURCE_DIR}/tests/mpi/main.cpp)
target_link_libraries(test_near_null_space PRIVATE thinshell GTest::gtest)
target_compile_definitions(test_near_null_space PRIVATE
                           THINSHELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(np 1 2)
  thinshell_test(near_null_space_np${np} NP ${np} PROGRAM $<TARGET_FILE:test_near_null_space>
                 ${SOLVERS} TIMEOUT 120)
endforeach()
