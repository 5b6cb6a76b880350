# Verification against published answers (docs/benchmarks.md, section 1 for the plates) and
# stability at the extremes (issue 5 item 4). Each run writes into runs/<name>; a checker reads its
# summary.json, and the model advice's check its warnings.
set(RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CASES ${CMAKE_CURRENT_SOURCE_DIR}/cases)
set(EX ${PROJECT_SOURCE_DIR}/examples)
set(MESHES ${PROJECT_SOURCE_DIR}/meshes)
set(CHECK_REF ${THINSHELL_PYTHON} ${PROJECT_SOURCE_DIR}/tests/solver/check_reference.py)
set(CHECK_VER ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_verification.py)

# verify_run(NAME NP n ARGS ... [WARNINGS code...] [CHECK suffix command...]...): thinshell on n
# ranks (alone on 1, under mpiexec on more) into ${RUN}/NAME, the fixture NAME, and its checkers
# (thinshell_test(), tests/cmake/ThinshellTest.cmake). Model advice on these runs: none but where
# the hinge model meets what it lacks (slivers; the V's Transfinite right triangles and free
# side edges).
function(verify_run name)
  thinshell_test(${name} SINGLETON OUTPUT ${RUN}/${name} FIXTURE ${name} LABELS verification
                 TIMEOUT 300 ${ARGN})
endfunction()
# The checkers that compare runs.
set(VERIFY_CHECK LABELS verification TIMEOUT 60)

# 1. Section 1 plates, within 1 % of the series / closed-form center deflection.
#    Squares at h = 1/64 (the examples' size), disks at h = 1/32. The examples' (and the default)
#    morley model: nonlinear path on 1 rank, -model_linear on 2 ranks; errors there
#    (docs/VERIFICATION.md): ss point +0.35 %, disk uniform +0.27 %, disk point +0.81 %, and
#    clamped point +0.77 % (against the series' 0.00561202 of tests/solver/plate_series.py;
#    +0.99 % against Timoshenko's 0.0056): Morley's element converges at order 1.2-1.5 under a
#    point load (+0.22 % at h = 1/128), so that case is checked within 1.5 %. The hinge model on
#    1 rank: ss point +0.13 %, clamped point +0.34 %, disk uniform +0.06 %, disk point +0.38 %.
foreach(c plate_ss_point plate_clamped_point disk_clamped disk_clamped_point)
  set(tol 0.01)
  if(c STREQUAL plate_clamped_point)
    set(tol 0.015)
  endif()
  verify_run(${c}_np1 NP 1 ARGS ${EX}/${c}.yaml WARNINGS
             CHECK reference ${CHECK_REF} ${RUN}/${c}_np1 ${tol})
  verify_run(${c}_linear_np2 NP 2 ARGS ${EX}/${c}.yaml -model_linear WARNINGS
             CHECK reference ${CHECK_REF} ${RUN}/${c}_linear_np2 ${tol})
  verify_run(${c}_hinge_np1 NP 1 ARGS ${EX}/${c}.yaml -model_bending hinge WARNINGS
             CHECK reference ${CHECK_REF} ${RUN}/${c}_hinge_np1 0.01)
endforeach()

# 4a. Thickness sweep t/a = 1e-1 .. 1e-4 (1e-5 is tests/solver thin_plate_1e-5): simply
#     supported square, h = 1/64, load scaled so that w = 4e-4 t (D = 1e5 t^3,
#     q = 4e-4 t D / 0.00406235 = 9846.5174 t^4). Default Newton tolerances and bending model
#     (morley: +0.063 % at every t); within 1 %. No warning (t = span/10 is still thin).
foreach(pair "1e-1;0.98465174;4e-5" "1e-2;9.8465174e-5;4e-6" "1e-3;9.8465174e-9;4e-7"
             "1e-4;9.8465174e-13;4e-8")
  list(GET pair 0 t)
  list(GET pair 1 q)
  list(GET pair 2 w)
  verify_run(thickness_${t} NP 1 ARGS ${EX}/plate_simply_supported.yaml -material_thickness ${t}
             -load_pressure ${q} -reference_value ${w} -reference_source t/a=${t} WARNINGS
             CHECK reference ${CHECK_REF} ${RUN}/thickness_${t} 0.01)
endforeach()

# 4b. Large deflection, membrane dominated: clamped disk (in-plane fixed edge), t = 1e-3,
#     h = 0.05, 10 load steps. q = 0.39072 gives w/t ~ 46, 8 q gives w/t ~ 93.
#     (i) w(8q)/w(q) -> 2 (membrane limit w ~ q^(1/3)); within 0.01 (computed 2.002).
#     (ii) Hencky's membrane solution, nu = 0.3: w0 = 0.662 a (q a / (E t))^(1/3) = 0.09400 at
#          8q (Timoshenko & Woinowsky-Krieger, sec. 96); within 2 % (computed -1.1 %; bending
#          stiffness and the 3-digit coefficient account for part of it).
#     Membrane dominated, so the bending model hardly matters: the hinge model, 2.2 times faster
#     than morley, which gives the same deflections to 1e-4.
foreach(q 0.39072 3.12576)
  verify_run(large_deflection_q${q} NP 1 ARGS ${EX}/disk_clamped.yaml -model_bending hinge
             -mesh_size 0.05 -material_thickness 1e-3 -load_pressure ${q} -load_steps 10
             -reference_value 1 WARNINGS)
endforeach()
thinshell_test(large_deflection_ratio ${VERIFY_CHECK}
               REQUIRES large_deflection_q3.12576 large_deflection_q0.39072
               COMMAND ${CHECK_VER} ratio ${RUN}/large_deflection_q3.12576
                       ${RUN}/large_deflection_q0.39072 center z 2 0.01)
thinshell_test(large_deflection_hencky ${VERIFY_CHECK} REQUIRES large_deflection_q3.12576
               COMMAND ${CHECK_VER} value ${RUN}/large_deflection_q3.12576 center z 0.09400 0.02)

# 4c. Sliver triangles (aspect ratio h/w ~ 1e3 at h = 1/64) in a strip of width 1.5e-5 along
#     the left edge (meshes/square_sliver.geo). Clamped: within 1 % (computed +0.31 %).
#     Simply supported: converges, but the slivers' hinges (weight 3|e|^2/A_e ~ h/w) lock the
#     twist along the pinned edge and the plate is 30 % too stiff: checked for convergence only
#     (tolerance 0.35, documented in docs/VERIFICATION.md as a limitation of the hinge model).
#     The morley model is unaffected (+0.064 %, as without the slivers): within 1 %, unwarned.
set(SLIVER -mesh_file ${MESHES}/square_sliver.geo)
verify_run(sliver_clamped NP 1 ARGS ${EX}/plate_clamped.yaml ${SLIVER} -model_bending hinge
           WARNINGS sliver CHECK reference ${CHECK_REF} ${RUN}/sliver_clamped 0.01)
verify_run(sliver_ss NP 1 ARGS ${EX}/plate_simply_supported.yaml ${SLIVER} -model_bending hinge
           WARNINGS sliver CHECK converges ${CHECK_REF} ${RUN}/sliver_ss 0.35)
verify_run(sliver_ss_morley NP 1 ARGS ${EX}/plate_simply_supported.yaml ${SLIVER}
           -model_bending morley WARNINGS
           CHECK reference ${CHECK_REF} ${RUN}/sliver_ss_morley 0.01)

# 4d. Nearly folded hinges: a V folded by 179 deg (meshes/v_fold.geo), far edges clamped,
#     flaps pushed apart; converges, and the answer is mirror-symmetric to 1e-6, on 1 and 2 ranks.
foreach(np 1 2)
  verify_run(v_fold_np${np} NP ${np} ARGS ${CASES}/v_fold.yaml
             WARNINGS structured_mesh hinge_nu_free_edge
             CHECK mirror ${CHECK_VER} mirror ${RUN}/v_fold_np${np} a b foldmid --axis z
                          --rtol 1e-6)
endforeach()
