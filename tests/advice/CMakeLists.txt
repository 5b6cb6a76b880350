# Model advice (issue 12, item 2): every warning triggered by a small case, and absent from the
# clean ones. Each case runs thinshell through tests/cmake/expect.cmake (exit 0, each warning
# printed once on rank 0 as "thinshell: warning: ...", matching MATCH when given), then
# check_warnings.py checks that summary.json's "warnings" hold exactly the expected codes (none
# for a clean case). The cases change one thing of a clean case (cases/*.yaml), so each warning's
# trigger is that one thing. The decisions at their thresholds are unit tests
# (tests/unit/advice_test.cpp), the measurements on real meshes MPI tests
# (tests/mpi/advice_test.cpp).
set(RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CASES ${CMAKE_CURRENT_SOURCE_DIR}/cases)
set(MESHES ${PROJECT_SOURCE_DIR}/meshes)
set(NOISE "PETSC ERROR|WARNING! There are options you set|thinshell: error")

# advice_case(NAME NP n COUNT n [MATCH regex] ARGS thinshell arguments... WARNINGS [code...]):
# thinshell (alone on 1 rank, else under mpiexec) into ${RUN}/NAME as the test advice_NAME, which
# must print COUNT warnings ("thinshell: warning: " on rank 0), one matching MATCH (${W}...: the
# warning's line); then advice_NAME_warnings checks summary.json's codes (thinshell_test(),
# tests/cmake/ThinshellTest.cmake).
set(ADVICE LABELS advice TIMEOUT 300 SINGLETON COUNT_REGEX "thinshell: warning:" REJECT "${NOISE}")
set(W "thinshell: warning: [^\n]*")
function(advice_case name)
  thinshell_test(advice_${name} OUTPUT ${RUN}/${name} ${ADVICE} ${ARGN})
endfunction()

set(PLATE ${CASES}/plate.yaml)
set(SHELL ${CASES}/shell.yaml)
set(DISK ${CASES}/disk_pinned.yaml)
set(HINGE -model_bending hinge)
set(MIDEDGE -model_bending midedge)

# Clean cases: no warning at all. The clamped square of the examples with the default (morley)
# model on the nonlinear path, as the issue names it; and the small cases below as they are.
advice_case(clean_plate_clamped NP 1 COUNT 0 ARGS ${PROJECT_SOURCE_DIR}/examples/plate_clamped.yaml
            WARNINGS)
advice_case(clean_plate NP 2 COUNT 0 ARGS ${PLATE} WARNINGS)
advice_case(clean_shell NP 1 COUNT 0 ARGS ${SHELL} WARNINGS)
advice_case(clean_disk_pinned NP 1 COUNT 0 ARGS ${DISK} WARNINGS)
# The hinge model where nu does not matter (a flat plate, straight held edges, pressure) and the
# averaged mid-edge model on an unstructured mesh: no warning either.
advice_case(clean_plate_hinge NP 1 COUNT 0 ARGS ${PLATE} ${HINGE} WARNINGS)
advice_case(clean_plate_pinned_hinge NP 1 COUNT 0 ARGS ${PLATE} ${HINGE} -bc_clamped left,right
            -bc_pinned top,bottom WARNINGS)
advice_case(clean_plate_midedge NP 1 COUNT 0 ARGS ${PLATE} ${MIDEDGE} WARNINGS)
# The same load on the nonlinear path as linear_large_deflection's below: no warning (it is
# -model_linear's).
advice_case(clean_nonlinear_large_deflection NP 1 COUNT 0 ARGS ${PLATE} -model_linear false
            -load_pressure 0.1 WARNINGS)

# The hinge model where nu matters.
advice_case(hinge_nu_curved NP 1 COUNT 1
            MATCH "${W}the shell is curved \\(radius of curvature about [0-9.]+, span\\^2/\\(R t\\) = [0-9.]+\\)[^\n]*effective Poisson ratio of -1/3"
            ARGS ${SHELL} ${HINGE} WARNINGS hinge_nu_curved)
foreach(np 1 2)
  advice_case(hinge_nu_free_edge_np${np} NP ${np} COUNT 1
              MATCH "${W}3 of the boundary's length 4 is free"
              ARGS ${PLATE} ${HINGE} -bc_clamped left WARNINGS hinge_nu_free_edge)
  advice_case(hinge_nu_curved_support_np${np} NP ${np} COUNT 1
              MATCH "${W}pinned\\) edge is curved \\(it turns by 6.28 rad[^\n]*disk then deflects 1.72 times"
              ARGS ${DISK} ${HINGE} WARNINGS hinge_nu_curved_support)
endforeach()
advice_case(hinge_nu_inplane_traction NP 1 COUNT 1
            MATCH "${W}loaded in its plane \\(-load_traction\\)" ARGS ${PLATE} ${HINGE}
            -load_traction 1e-4,0,0 WARNINGS hinge_nu_inplane)
advice_case(hinge_nu_inplane_displace NP 1 COUNT 1
            MATCH "${W}loaded in its plane \\(-bc_displace_right\\)" ARGS ${PLATE} ${HINGE}
            -bc_clamped left -bc_pinned top,bottom -bc_displace right
            -bc_displace_right -1e-6,0,0 WARNINGS hinge_nu_inplane)

# Meshes the hinge and the averaged mid-edge models fail on, found from the triangles' angles
# and the neighbours' symmetry (the mesh files' names play no part): meshes/square_structured.geo
# (one diagonal direction, n = 16) and tests/meshes/square_alternating.geo (alternating).
set(STRUCTURED -mesh_file ${MESHES}/square_structured.geo)
set(ALTERNATING -mesh_file ${PROJECT_SOURCE_DIR}/tests/meshes/square_alternating.geo)
advice_case(structured_hinge NP 1 COUNT 1
            MATCH "${W}100 % of the triangles are right-angled" ARGS ${PLATE} ${HINGE} ${STRUCTURED}
            WARNINGS structured_mesh)
advice_case(structured_hinge_alternating NP 1 COUNT 1
            MATCH "${W}100 % of the triangles are right-angled" ARGS ${PLATE} ${HINGE} ${ALTERNATING}
            WARNINGS structured_mesh)
foreach(np 1 2)
  advice_case(structured_midedge_alternating_np${np} NP ${np} COUNT 1
              MATCH "${W}6[0-9] % of the interior edges join mirror-image triangles"
              ARGS ${PLATE} ${MIDEDGE} ${ALTERNATING} WARNINGS structured_mesh)
endforeach()
# midedge with the diagonals one way, morley on alternating diagonals: right, no warning.
advice_case(clean_structured_midedge NP 1 COUNT 0 ARGS ${PLATE} ${MIDEDGE} ${STRUCTURED} WARNINGS)
advice_case(clean_alternating_morley NP 1 COUNT 0 ARGS ${PLATE} ${ALTERNATING} WARNINGS)

# Slivers (meshes/square_sliver.geo: a strip of aspect ratio about 1e3) with the hinge model;
# the morley model is right on them (tests/verification sliver_ss_morley) and is not warned.
foreach(np 1 2)
  advice_case(sliver_np${np} NP ${np} COUNT 1
              MATCH "${W}sliver triangle\\(s\\) \\(longest edge over smallest altitude above 30. the worst [0-9.e+]+, gmsh element [0-9]+\\)"
              ARGS ${PLATE} ${HINGE} -mesh_file ${MESHES}/square_sliver.geo WARNINGS sliver)
endforeach()
advice_case(sliver_midedge NP 1 COUNT 1 ARGS ${PLATE} ${MIDEDGE}
            -mesh_file ${MESHES}/square_sliver.geo WARNINGS sliver)
advice_case(clean_sliver_morley NP 1 COUNT 0 ARGS ${PLATE} -mesh_file ${MESHES}/square_sliver.geo
            WARNINGS)

# Thickness: a tenth of the span (the plate, t = 0.2) or of the curvature radius (the shell,
# t = 0.15 on R = 1, also 0.15 of its span).
advice_case(thick_plate NP 1 COUNT 1 MATCH "${W}the thickness 0.2 is 0.2 times the span \\(1\\)"
            ARGS ${PLATE} -material_thickness 0.2 WARNINGS thick)
advice_case(thick_shell NP 1 COUNT 1
            MATCH "${W}the thickness 0.15 is 0.15 times the span \\(1\\) and 0.1[0-9]* times the radius of curvature"
            ARGS ${SHELL} -material_thickness 0.15 WARNINGS thick)

# The bending boundary layer: the shell with h = 0.25 against sqrt(R t) = 0.22.
advice_case(boundary_layer NP 1 COUNT 1
            MATCH "${W}too coarse for the shell's bending boundary layer[^\n]*sqrt\\(R t\\) = 0.2"
            ARGS ${SHELL} -mesh_size 0.25 WARNINGS boundary_layer)

# Nothing to solve: the whole surface pinned.
advice_case(all_held NP 1 COUNT 1 MATCH "${W}every displacement of the mesh is held"
            ARGS ${PLATE} -bc_pinned plate WARNINGS all_held)

# After the solve: -model_linear past small-deflection theory, by the deflection (q = 0.1:
# w = 0.14 t on this coarse mesh), and by the deflection and the rotation (q = 10: w = 14 t,
# 0.4 rad).
foreach(np 1 2)
  advice_case(linear_large_deflection_np${np} NP ${np} COUNT 1
              MATCH "${W}-model_linear assumes small deflections, but the solution has a deflection .w. of [0-9.e-]+ = 0.1[0-9]* t \\(above t/10\\),"
              ARGS ${PLATE} -load_pressure 0.1 WARNINGS linear_large_deflection)
endforeach()
advice_case(linear_large_rotation NP 1 COUNT 1
            MATCH "${W}= 1[0-9.]* t \\(above t/10\\) and normals turning by 0.[0-9]+ rad \\(above 0.05\\)"
            ARGS ${PLATE} -load_pressure 10 WARNINGS linear_large_deflection)

# The default bending model is morley: -help says so.
thinshell_test(advice_default_model_help ARGS -help LABELS advice TIMEOUT 60
               MATCH "-model_bending <now morley : formerly morley>[^\n]*morley = the default")
