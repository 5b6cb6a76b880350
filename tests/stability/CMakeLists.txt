# Stability (issue 10): no false convergence at a limit point, arc-length continuation through
# the hinged roof's limit points (Sze, Liu & Lo 2004), linear buckling of an Euler strip and of a
# simply supported plate, the post-buckling path of an imperfect strip, and the bad inputs of
# these analyses.
set(STAB_RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(STAB_CASES ${CMAKE_CURRENT_SOURCE_DIR}/cases)
set(CHECK_STAB ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_stability.py)
set(CHECK_OUT ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tools/check_output.py)
set(EX ${PROJECT_SOURCE_DIR}/examples)
set(NOISE "PETSC ERROR|[Cc]ore dumped|Segmentation|WARNING! There are options you set")

# stab_run(NAME NP n [EXIT_CODE rc] ARGS ... [CHECK suffix command...]...): thinshell into
# ${STAB_RUN}/NAME, the fixture NAME, which must exit 0 (or rc) with no noise; its checkers are
# the tests NAME_suffix (thinshell_test(), tests/cmake/ThinshellTest.cmake).
set(STAB LABELS stability TIMEOUT 600 REJECT "${NOISE}" CHECK_TIMEOUT 120)
function(stab_run name)
  thinshell_test(${name} OUTPUT ${STAB_RUN}/${name} FIXTURE ${name} ${STAB} ${ARGN})
endfunction()
# The checkers that compare runs.
set(STAB_CHECK LABELS stability TIMEOUT 120)

# No false convergence: load control on the roof fails at the upper limit point (exit 1, with a
# message that points at arc-length), and every step it saved is an equilibrium (|F| at the
# residual's round-off floor, about 2e-6 here, against 37.5 for a load step).
stab_run(roof_load_control NP 1 EXIT_CODE 1 ARGS ${STAB_CASES}/roof_load_control.yaml WARNINGS
         CHECK residuals ${CHECK_STAB} residuals ${STAB_RUN}/roof_load_control 1e-3)
# The same roof on the iterative path (h = 16): the inexact Newton iterates jump past the upper
# limit point to the stiffening branch and all 20 steps converge (equilibria), but load control
# has stepped over the snap-through: the model advice says so (snap_through, between load
# factors 0.7 and 0.75: the energy falls by 4.25 times the bound of a stable path), where the
# direct path above stops with no such warning.
stab_run(roof_load_control_iterative NP 2 ARGS ${STAB_CASES}/roof_load_control.yaml -mesh_size 16
         -solver iterative WARNINGS snap_through
         CHECK residuals ${CHECK_STAB} residuals ${STAB_RUN}/roof_load_control_iterative 1e-3)

# Arc-length through both limit points against Sze's table 9a (2 %), the stability along the
# path (negative eigenvalues only between the limit points), on 1 and 2 ranks agreeing to 1e-8.
foreach(np 1 2)
  stab_run(roof_arclength_np${np} NP ${np} ARGS ${EX}/hinged_roof.yaml
           CHECK sze ${CHECK_STAB} roof ${STAB_RUN}/roof_arclength_np${np}
           CHECK output ${CHECK_OUT} ${STAB_RUN}/roof_arclength_np${np})
endforeach()
thinshell_test(roof_arclength_ranks_agree ${STAB_CHECK}
               REQUIRES roof_arclength_np1 roof_arclength_np2
               COMMAND ${CHECK_OUT} ${STAB_RUN}/roof_arclength_np1
                       --compare ${STAB_RUN}/roof_arclength_np2 --rtol 1e-8)

# The corrector on the direct path solves its bordered system once an iteration, by GMRES on the
# factorization kept from an earlier iterate (src/solver/bordered.cpp); without factor reuse it
# factors every iterate and solves K a = -F and K b = q (exact Newton): the same path, step by
# step, to 1e-7 (h = 16, 2 ranks, against roof_arclength_direct_h16 below).
stab_run(roof_arclength_no_reuse NP 2 ARGS ${EX}/hinged_roof.yaml -mesh_size 16
         -solver_factor_reuse false)
thinshell_test(roof_arclength_bordered_agrees ${STAB_CHECK}
               REQUIRES roof_arclength_direct_h16 roof_arclength_no_reuse
               COMMAND ${CHECK_OUT} ${STAB_RUN}/roof_arclength_direct_h16
                       --compare ${STAB_RUN}/roof_arclength_no_reuse --rtol 1e-7)

# Arc-length with the other bending models (no edge unknowns): through both limit points onto
# the stiffening branch, with the stability pattern of the morley run. Their answers carry their
# known biases (the hinge model's effective nu = -1/3: upper limit -6.6 %; midedge on this
# unstructured mesh: lower limit +3.5 %), hence the wider tolerances.
foreach(model hinge midedge)
  if(model STREQUAL "hinge")
    set(tol 0.08)
  else()
    set(tol 0.05)
  endif()
  stab_run(roof_arclength_${model} NP 1 ARGS ${EX}/hinged_roof.yaml -model_bending ${model}
           CHECK path ${CHECK_STAB} roof ${STAB_RUN}/roof_arclength_${model} ${tol})
endforeach()

# Without a factorization (-solver iterative: MINRES through the limit points, the stability
# from LOBPCG or Jacobi-Davidson): the path against Sze's (3 %, h = 16), and the same steps, negative eigenvalue
# counts and eigenvalue nearest zero (1e-4 of its scale) as the direct path's inertia and inverse
# iteration on the same mesh.
stab_run(roof_arclength_iterative NP 2 ARGS ${EX}/hinged_roof.yaml -mesh_size 16 -solver iterative
         CHECK sze ${CHECK_STAB} roof ${STAB_RUN}/roof_arclength_iterative 0.03)
stab_run(roof_arclength_bddc NP 2 ARGS ${EX}/hinged_roof.yaml -mesh_size 16 -solver bddc)
stab_run(roof_arclength_direct_h16 NP 2 ARGS ${EX}/hinged_roof.yaml -mesh_size 16)
thinshell_test(roof_arclength_iterative_stability ${STAB_CHECK}
               REQUIRES roof_arclength_iterative roof_arclength_direct_h16
               COMMAND ${CHECK_STAB} same_stability ${STAB_RUN}/roof_arclength_iterative
                       ${STAB_RUN}/roof_arclength_direct_h16 1e-4)
# ... and with -solver bddc (GMRES through the limit points: PCBDDC of an indefinite tangent is
# indefinite).
thinshell_test(roof_arclength_bddc_stability ${STAB_CHECK}
               REQUIRES roof_arclength_bddc roof_arclength_direct_h16
               COMMAND ${CHECK_STAB} same_stability ${STAB_RUN}/roof_arclength_bddc
                       ${STAB_RUN}/roof_arclength_direct_h16 1e-4)

# ... and under load control when asked (-stability_iterative true; auto leaves it to arc-length):
# the clamped plate in two load steps, the lowest eigenvalue as the direct path's.
stab_run(plate_stability_iterative NP 2 ARGS ${EX}/plate_clamped.yaml -mesh_size 0.05
         -load_steps 2 -solver iterative -stability_iterative true)
stab_run(plate_stability_direct NP 2 ARGS ${EX}/plate_clamped.yaml -mesh_size 0.05 -load_steps 2)
thinshell_test(plate_stability_iterative_same ${STAB_CHECK}
               REQUIRES plate_stability_iterative plate_stability_direct
               COMMAND ${CHECK_STAB} same_stability ${STAB_RUN}/plate_stability_iterative
                       ${STAB_RUN}/plate_stability_direct 1e-4)

# Linear buckling: the Euler strip, P_cr = pi^2 E t^3 b / (12 L^2) = 9.8696 (1 %), on 1 and 2
# ranks, and the simply supported square in uniaxial compression, N_cr = 4 pi^2 D / b^2 (1 %).
foreach(np 1 2)
  stab_run(euler_strip_np${np} NP ${np} ARGS ${EX}/euler_strip_buckling.yaml -mesh_size 0.25
           CHECK pcr ${CHECK_STAB} buckling ${STAB_RUN}/euler_strip_np${np} 9.8696044 0.01
           CHECK output ${CHECK_OUT} ${STAB_RUN}/euler_strip_np${np})
endforeach()
thinshell_test(euler_strip_ranks_agree ${STAB_CHECK} REQUIRES euler_strip_np1 euler_strip_np2
               COMMAND ${CHECK_OUT} ${STAB_RUN}/euler_strip_np1
                       --compare ${STAB_RUN}/euler_strip_np2 --rtol 1e-8)
stab_run(plate_buckling NP 2 ARGS ${EX}/plate_buckling.yaml
         CHECK ncr ${CHECK_STAB} buckling ${STAB_RUN}/plate_buckling 0.036152397 0.01)

# The imperfect strip (its first mode, amplitude L / 10^4) past the buckling load by arc-length:
# the load along the path within 1 % of the pinned elastica's from w/L = 0.05 to 0.3.
# The same imperfect strip (amplitude L / 10^5) under load control to 1.2 P_cr in 24 steps: its
# steep but stable rise past the buckling load is no snap-through (no warning; a first criterion
# on the growth of the load's work alone warned here).
stab_run(strip_load_control NP 1 ARGS ${STAB_CASES}/strip_postbuckling.yaml
         -imperfection ${STAB_RUN}/euler_strip_np1 -imperfection_amplitude 0.0001
         -load_control load -load_steps 24 -load_force_right -11.8435,0,0
         REQUIRES euler_strip_np1 WARNINGS)
stab_run(strip_postbuckling NP 2 ARGS ${STAB_CASES}/strip_postbuckling.yaml
         -imperfection ${STAB_RUN}/euler_strip_np1 -imperfection_amplitude 0.001
         REQUIRES euler_strip_np1
         CHECK elastica ${CHECK_STAB} elastica ${STAB_RUN}/strip_postbuckling)

# Interrupted and restarted arc-length run (the roof, 2 ranks): the restarted run takes the same
# steps (it reads the path's tangent back) and reaches the uninterrupted run's states to 1e-8.
# Two uninterrupted 2-rank runs differ by round-off (MUMPS assembles its fronts in the order
# the ranks' contributions arrive: 1e-16 at the first step), which 38 steps along the path past
# two limit points amplify to 1e-10 (measured: 1.2e-10 in the bottom stress at step 2); a
# restart that lost or changed the path's tangent differs at the solution's first digits.
string(REPLACE ";" " " mpiexec_signals "${THINSHELL_MPIEXEC_SIGNALS}")
thinshell_test(roof_arclength_restart NP 2
  COMMAND ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tests/reliability/interrupt_restart.py
          --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec "${mpiexec_signals}" --np 2
          --check ${PROJECT_SOURCE_DIR}/tools/check_output.py
          --workdir ${STAB_RUN}/roof_restart --rtol 1e-8 ${EX}/hinged_roof.yaml -mesh_size 16
  LABELS stability reliability TIMEOUT 900)

# Bad inputs: one line, exit 2, the output folder untouched.
# stab_bad(NAME MATCH regex ARGS ... [REQUIRES fixture...]): bad_NAME_np1 and bad_NAME_np2.
set(STAB_BAD EXIT_CODE 2 COUNT_REGEX "thinshell: error:" COUNT 1 REJECT "${NOISE}"
             LABELS stability bad_inputs TIMEOUT 120)
set(ERROR "thinshell: error: [^\n]*")
function(stab_bad name)
  foreach(np 1 2)
    thinshell_test(bad_${name}_np${np} NP ${np} OUTPUT ${STAB_RUN}/bad_${name}_np${np}
                   OUTPUT_AFTER EMPTY ${STAB_BAD} ${ARGN})
  endforeach()
endfunction()
set(GOOD ${PROJECT_SOURCE_DIR}/tests/bad_inputs/cases/good.yaml)
stab_bad(arclength_linear MATCH "${ERROR}option -load_control arclength [^\n]*-model_linear"
         ARGS ${GOOD} -load_control arclength -model_linear)
stab_bad(buckling_tension
         MATCH "${ERROR}-analysis buckling: no positive buckling load factor: every load factor found is negative"
         ARGS ${STAB_CASES}/strip_tension.yaml)
stab_bad(imperfection_missing
         MATCH "${ERROR}-imperfection [^\n]*no_such_run: there is no '[^']*solution.h5'"
         ARGS ${GOOD} -imperfection ${STAB_RUN}/no_such_run -imperfection_amplitude 0.01)
stab_bad(imperfection_other_mesh
         MATCH "${ERROR}-imperfection [^\n]*its solution.h5 has [0-9]+ vertices, this mesh has [0-9]+"
         ARGS ${GOOD} -imperfection ${STAB_RUN}/euler_strip_np1 -imperfection_amplitude 0.01
         REQUIRES euler_strip_np1)
stab_bad(imperfection_no_modes MATCH "${ERROR}-imperfection [^\n]*holds no buckling modes"
         ARGS ${STAB_CASES}/strip_postbuckling.yaml -mesh_size 0.25
              -imperfection ${STAB_RUN}/strip_postbuckling -imperfection_amplitude 0.01
         REQUIRES strip_postbuckling)
stab_bad(imperfection_mode
         MATCH "${ERROR}-imperfection [^\n]*mode 9 does not exist. its solution.h5 holds modes 1 to 4"
         ARGS ${STAB_CASES}/strip_postbuckling.yaml -imperfection ${STAB_RUN}/euler_strip_np1
              -imperfection_mode 9 -imperfection_amplitude 0.01
         REQUIRES euler_strip_np1)
stab_bad(imperfection_amplitude MATCH "${ERROR}option -imperfection [^\n]*needs -imperfection_amplitude"
         ARGS ${GOOD} -imperfection ${STAB_RUN}/euler_strip_np1)
