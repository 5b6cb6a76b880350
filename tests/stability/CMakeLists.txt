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

# stab_run(NAME NP n [EXIT_CODE rc] ARGS ...): thinshell into ${STAB_RUN}/NAME as a fixture.
function(stab_run name)
  cmake_parse_arguments(S "" "NP;EXIT_CODE" "ARGS" ${ARGN})
  if(NOT DEFINED S_EXIT_CODE)
    set(S_EXIT_CODE 0)
  endif()
  set(cmd ${THINSHELL_MPIEXEC} -n ${S_NP} $<TARGET_FILE:thinshell_exe> ${S_ARGS}
          -output ${STAB_RUN}/${name})
  string(REPLACE ";" "|" cmd "${cmd}")
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DCMD=${cmd} -DEXIT_CODE=${S_EXIT_CODE}
                                "-DREJECT=${NOISE}" -P ${PROJECT_SOURCE_DIR}/tests/e2e/expect.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 600 LABELS stability PROCESSORS ${S_NP}
                       FIXTURES_SETUP ${name})
endfunction()

# stab_check(NAME FIXTURES f... COMMAND ...)
function(stab_check name)
  cmake_parse_arguments(C "" "" "FIXTURES;COMMAND" ${ARGN})
  add_test(NAME ${name} COMMAND ${C_COMMAND})
  set_tests_properties(${name} PROPERTIES TIMEOUT 120 LABELS stability
                       FIXTURES_REQUIRED "${C_FIXTURES}")
endfunction()

# No false convergence: load control on the roof fails at the upper limit point (exit 1, with a
# message that points at arc-length), and every step it saved is an equilibrium (|F| at the
# residual's round-off floor, about 2e-6 here, against 37.5 for a load step).
stab_run(roof_load_control NP 1 EXIT_CODE 1 ARGS ${STAB_CASES}/roof_load_control.yaml)
stab_check(roof_load_control_residuals FIXTURES roof_load_control
           COMMAND ${CHECK_STAB} residuals ${STAB_RUN}/roof_load_control 1e-3)
thinshell_expect_warnings(roof_load_control ${STAB_RUN}/roof_load_control)
# The same roof on the iterative path (h = 16): the inexact Newton iterates jump past the upper
# limit point to the stiffening branch and all 20 steps converge (equilibria), but load control
# has stepped over the snap-through: the model advice says so (snap_through, between load
# factors 0.7 and 0.75: the energy falls by 4.25 times the bound of a stable path), where the
# direct path above stops with no such warning.
stab_run(roof_load_control_iterative NP 2 ARGS ${STAB_CASES}/roof_load_control.yaml -mesh_size 16
         -solver iterative)
thinshell_expect_warnings(roof_load_control_iterative ${STAB_RUN}/roof_load_control_iterative
                          snap_through)
stab_check(roof_load_control_iterative_residuals FIXTURES roof_load_control_iterative
           COMMAND ${CHECK_STAB} residuals ${STAB_RUN}/roof_load_control_iterative 1e-3)

# Arc-length through both limit points against Sze's table 9a (2 %), the stability along the
# path (negative eigenvalues only between the limit points), on 1 and 2 ranks agreeing to 1e-8.
foreach(np 1 2)
  stab_run(roof_arclength_np${np} NP ${np} ARGS ${EX}/hinged_roof.yaml)
  stab_check(roof_arclength_np${np}_sze FIXTURES roof_arclength_np${np}
             COMMAND ${CHECK_STAB} roof ${STAB_RUN}/roof_arclength_np${np})
  stab_check(roof_arclength_np${np}_output FIXTURES roof_arclength_np${np}
             COMMAND ${CHECK_OUT} ${STAB_RUN}/roof_arclength_np${np})
endforeach()
stab_check(roof_arclength_ranks_agree FIXTURES "roof_arclength_np1;roof_arclength_np2"
           COMMAND ${CHECK_OUT} ${STAB_RUN}/roof_arclength_np1
                   --compare ${STAB_RUN}/roof_arclength_np2 --rtol 1e-8)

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
  stab_run(roof_arclength_${model} NP 1 ARGS ${EX}/hinged_roof.yaml -model_bending ${model})
  stab_check(roof_arclength_${model}_path FIXTURES roof_arclength_${model}
             COMMAND ${CHECK_STAB} roof ${STAB_RUN}/roof_arclength_${model} ${tol})
endforeach()

# Without a factorization (-solver iterative: MINRES through the limit points, the stability
# from LOBPCG or Jacobi-Davidson): the path against Sze's (3 %, h = 16), and the same steps, negative eigenvalue
# counts and eigenvalue nearest zero (1e-4 of its scale) as the direct path's inertia and inverse
# iteration on the same mesh.
stab_run(roof_arclength_iterative NP 2 ARGS ${EX}/hinged_roof.yaml -mesh_size 16 -solver iterative)
stab_run(roof_arclength_bddc NP 2 ARGS ${EX}/hinged_roof.yaml -mesh_size 16 -solver bddc)
stab_run(roof_arclength_direct_h16 NP 2 ARGS ${EX}/hinged_roof.yaml -mesh_size 16)
stab_check(roof_arclength_iterative_sze FIXTURES roof_arclength_iterative
           COMMAND ${CHECK_STAB} roof ${STAB_RUN}/roof_arclength_iterative 0.03)
stab_check(roof_arclength_iterative_stability
           FIXTURES "roof_arclength_iterative;roof_arclength_direct_h16"
           COMMAND ${CHECK_STAB} same_stability ${STAB_RUN}/roof_arclength_iterative
                   ${STAB_RUN}/roof_arclength_direct_h16 1e-4)
# ... and with -solver bddc (GMRES through the limit points: PCBDDC of an indefinite tangent is
# indefinite).
stab_check(roof_arclength_bddc_stability FIXTURES "roof_arclength_bddc;roof_arclength_direct_h16"
           COMMAND ${CHECK_STAB} same_stability ${STAB_RUN}/roof_arclength_bddc
                   ${STAB_RUN}/roof_arclength_direct_h16 1e-4)

# ... and under load control when asked (-stability_iterative true; auto leaves it to arc-length):
# the clamped plate in two load steps, the lowest eigenvalue as the direct path's.
stab_run(plate_stability_iterative NP 2 ARGS ${EX}/plate_clamped.yaml -mesh_size 0.05
         -load_steps 2 -solver iterative -stability_iterative true)
stab_run(plate_stability_direct NP 2 ARGS ${EX}/plate_clamped.yaml -mesh_size 0.05 -load_steps 2)
stab_check(plate_stability_iterative_same FIXTURES
           "plate_stability_iterative;plate_stability_direct"
           COMMAND ${CHECK_STAB} same_stability ${STAB_RUN}/plate_stability_iterative
                   ${STAB_RUN}/plate_stability_direct 1e-4)

# Linear buckling: the Euler strip, P_cr = pi^2 E t^3 b / (12 L^2) = 9.8696 (1 %), on 1 and 2
# ranks, and the simply supported square in uniaxial compression, N_cr = 4 pi^2 D / b^2 (1 %).
foreach(np 1 2)
  stab_run(euler_strip_np${np} NP ${np} ARGS ${EX}/euler_strip_buckling.yaml -mesh_size 0.25)
  stab_check(euler_strip_np${np}_pcr FIXTURES euler_strip_np${np}
             COMMAND ${CHECK_STAB} buckling ${STAB_RUN}/euler_strip_np${np} 9.8696044 0.01)
  stab_check(euler_strip_np${np}_output FIXTURES euler_strip_np${np}
             COMMAND ${CHECK_OUT} ${STAB_RUN}/euler_strip_np${np})
endforeach()
stab_check(euler_strip_ranks_agree FIXTURES "euler_strip_np1;euler_strip_np2"
           COMMAND ${CHECK_OUT} ${STAB_RUN}/euler_strip_np1 --compare ${STAB_RUN}/euler_strip_np2
                   --rtol 1e-8)
stab_run(plate_buckling NP 2 ARGS ${EX}/plate_buckling.yaml)
stab_check(plate_buckling_ncr FIXTURES plate_buckling
           COMMAND ${CHECK_STAB} buckling ${STAB_RUN}/plate_buckling 0.036152397 0.01)

# The imperfect strip (its first mode, amplitude L / 10^4) past the buckling load by arc-length:
# the load along the path within 1 % of the pinned elastica's from w/L = 0.05 to 0.3.
# The same imperfect strip (amplitude L / 10^5) under load control to 1.2 P_cr in 24 steps: its
# steep but stable rise past the buckling load is no snap-through (no warning; a first criterion
# on the growth of the load's work alone warned here).
stab_run(strip_load_control NP 1 ARGS ${STAB_CASES}/strip_postbuckling.yaml
         -imperfection ${STAB_RUN}/euler_strip_np1 -imperfection_amplitude 0.0001
         -load_control load -load_steps 24 -load_force_right -11.8435,0,0)
set_tests_properties(strip_load_control PROPERTIES FIXTURES_REQUIRED euler_strip_np1)
thinshell_expect_warnings(strip_load_control ${STAB_RUN}/strip_load_control)
stab_run(strip_postbuckling NP 2 ARGS ${STAB_CASES}/strip_postbuckling.yaml
         -imperfection ${STAB_RUN}/euler_strip_np1 -imperfection_amplitude 0.001)
set_tests_properties(strip_postbuckling PROPERTIES FIXTURES_REQUIRED euler_strip_np1)
stab_check(strip_postbuckling_elastica FIXTURES strip_postbuckling
           COMMAND ${CHECK_STAB} elastica ${STAB_RUN}/strip_postbuckling)

# Interrupted and restarted arc-length run (the roof, 2 ranks): the restarted run takes the same
# steps (it reads the path's tangent back) and reaches the uninterrupted run's states to 1e-8.
# Two uninterrupted 2-rank runs differ by round-off (MUMPS assembles its fronts in the order
# the ranks' contributions arrive: 1e-16 at the first step), which 38 steps along the path past
# two limit points amplify to 1e-10 (measured: 1.2e-10 in the bottom stress at step 2); a
# restart that lost or changed the path's tangent differs at the solution's first digits.
string(REPLACE ";" " " mpiexec_str "${THINSHELL_MPIEXEC}")
add_test(NAME roof_arclength_restart
         COMMAND ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tests/reliability/interrupt_restart.py
                 --thinshell $<TARGET_FILE:thinshell_exe> --mpiexec "${mpiexec_str}" --np 2
                 --check ${PROJECT_SOURCE_DIR}/tools/check_output.py
                 --workdir ${STAB_RUN}/roof_restart --rtol 1e-8 ${EX}/hinged_roof.yaml
                 -mesh_size 16)
set_tests_properties(roof_arclength_restart PROPERTIES LABELS "stability;reliability" PROCESSORS 2
                     TIMEOUT 900)

# Bad inputs: one line, exit 2, the output folder untouched.
function(stab_bad name match)
  cmake_parse_arguments(B "" "" "ARGS;FIXTURES" ${ARGN})
  foreach(np 1 2)
    set(out ${STAB_RUN}/bad_${name}_np${np})
    set(cmd ${THINSHELL_MPIEXEC} -n ${np} $<TARGET_FILE:thinshell_exe> ${B_ARGS} -output ${out})
    string(REPLACE ";" "|" cmd "${cmd}")
    add_test(NAME bad_${name}_np${np}
             COMMAND ${CMAKE_COMMAND} -DCMD=${cmd} -DEXIT_CODE=2 -DOUTDIR=${out}
                     "-DMATCH=thinshell: error: [^\n]*${match}" "-DREJECT=${NOISE}"
                     "-DCOUNT_REGEX=thinshell: error:" -DCOUNT=1
                     -P ${PROJECT_SOURCE_DIR}/tests/bad_inputs/run_bad.cmake)
    set_tests_properties(bad_${name}_np${np} PROPERTIES LABELS "stability;bad_inputs"
                         PROCESSORS ${np} TIMEOUT 120)
    if(B_FIXTURES)
      set_tests_properties(bad_${name}_np${np} PROPERTIES FIXTURES_REQUIRED "${B_FIXTURES}")
    endif()
  endforeach()
endfunction()
set(GOOD ${PROJECT_SOURCE_DIR}/tests/bad_inputs/cases/good.yaml)
stab_bad(arclength_linear "option -load_control arclength [^\n]*-model_linear"
         ARGS ${GOOD} -load_control arclength -model_linear)
stab_bad(buckling_tension
         "-analysis buckling: no positive buckling load factor: every load factor found is negative"
         ARGS ${STAB_CASES}/strip_tension.yaml)
stab_bad(imperfection_missing "-imperfection [^\n]*no_such_run: there is no '[^']*solution.h5'"
         ARGS ${GOOD} -imperfection ${STAB_RUN}/no_such_run -imperfection_amplitude 0.01)
stab_bad(imperfection_other_mesh
         "-imperfection [^\n]*its solution.h5 has [0-9]+ vertices, this mesh has [0-9]+"
         ARGS ${GOOD} -imperfection ${STAB_RUN}/euler_strip_np1 -imperfection_amplitude 0.01
         FIXTURES euler_strip_np1)
stab_bad(imperfection_no_modes "-imperfection [^\n]*holds no buckling modes"
         ARGS ${STAB_CASES}/strip_postbuckling.yaml -mesh_size 0.25
              -imperfection ${STAB_RUN}/strip_postbuckling -imperfection_amplitude 0.01
         FIXTURES strip_postbuckling)
stab_bad(imperfection_mode "-imperfection [^\n]*mode 9 does not exist. its solution.h5 holds modes 1 to 4"
         ARGS ${STAB_CASES}/strip_postbuckling.yaml -imperfection ${STAB_RUN}/euler_strip_np1
              -imperfection_mode 9 -imperfection_amplitude 0.01
         FIXTURES euler_strip_np1)
stab_bad(imperfection_amplitude "option -imperfection [^\n]*needs -imperfection_amplitude"
         ARGS ${GOOD} -imperfection ${STAB_RUN}/euler_strip_np1)
