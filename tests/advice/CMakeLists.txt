# Model advice (issue 12, item 2): every warning triggered by a small case, and absent from the
# clean ones. Each case runs thinshell through expect.cmake (exit 0, each warning printed once on
# rank 0 as "thinshell: warning: ...", matching MATCH when given), then check_warnings.py checks
# that summary.json's "warnings" hold exactly the expected codes (none for a clean case). The
# cases change one thing of a clean case (cases/*.yaml), so each warning's trigger is that one
# thing. The decisions at their thresholds are unit tests (tests/unit/advice_test.cpp), the
# measurements on real meshes MPI tests (tests/mpi/advice_test.cpp).
set(RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(CASES ${CMAKE_CURRENT_SOURCE_DIR}/cases)
set(MESHES ${PROJECT_SOURCE_DIR}/meshes)
set(EXPECT ${PROJECT_SOURCE_DIR}/tests/e2e/expect.cmake)
set(CHECK_WARN ${THINSHELL_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_warnings.py)
set(NOISE "PETSC ERROR|WARNING! There are options you set|thinshell: error")

# advice_case(NAME NP n [CODES code...] [MATCH regex] ARGS thinshell arguments...): run into
# ${RUN}/NAME (test advice_NAME), then check its warnings (advice_NAME_warnings). MATCH is a
# regex on the warning's line (no ';' in it: write '.').
function(advice_case name)
  cmake_parse_arguments(A "" "NP;MATCH" "CODES;ARGS" ${ARGN})
  list(LENGTH A_CODES n)
  set(out ${RUN}/${name})
  if(A_NP GREATER 1)
    set(cmd ${THINSHELL_MPIEXEC} -n ${A_NP})
  else()
    set(cmd "")
  endif()
  list(APPEND cmd $<TARGET_FILE:thinshell_exe> ${A_ARGS} -output ${out})
  string(REPLACE ";" "|" cmd "${cmd}")
  set(defs -DCMD=${cmd} -DEXIT_CODE=0 "-DCOUNT_REGEX=thinshell: warning:" -DCOUNT=${n}
           "-DREJECT=${NOISE}")
  if(DEFINED A_MATCH)
    list(APPEND defs "-DMATCH=thinshell: warning: [^\n]*${A_MATCH}")
  endif()
  add_test(NAME advice_${name} COMMAND ${CMAKE_COMMAND} ${defs} -P ${EXPECT})
  set_tests_properties(advice_${name} PROPERTIES LABELS advice PROCESSORS ${A_NP} TIMEOUT 300
                       FIXTURES_SETUP advice_${name})
  add_test(NAME advice_${name}_warnings COMMAND ${CHECK_WARN} ${out} ${A_CODES})
  set_tests_properties(advice_${name}_warnings PROPERTIES LABELS advice TIMEOUT 60
                       FIXTURES_REQUIRED advice_${name})
endfunction()

set(PLATE ${CASES}/plate.yaml)
set(SHELL ${CASES}/shell.yaml)
set(DISK ${CASES}/disk_pinned.yaml)
set(HINGE -model_bending hinge)
set(MIDEDGE -model_bending midedge)

# Clean cases: no warning at all. The clamped square of the examples with the default (morley)
# model on the nonlinear path, as the issue names it; and the small cases below as they are.
advice_case(clean_plate_clamped NP 1 ARGS ${PROJECT_SOURCE_DIR}/examples/plate_clamped.yaml)
advice_case(clean_plate NP 2 ARGS ${PLATE})
advice_case(clean_shell NP 1 ARGS ${SHELL})
advice_case(clean_disk_pinned NP 1 ARGS ${DISK})
# The hinge model where nu does not matter (a flat plate, straight held edges, pressure) and the
# averaged mid-edge model on an unstructured mesh: no warning either.
advice_case(clean_plate_hinge NP 1 ARGS ${PLATE} ${HINGE})
advice_case(clean_plate_pinned_hinge NP 1 ARGS ${PLATE} ${HINGE} -bc_clamped left,right
            -bc_pinned top,bottom)
advice_case(clean_plate_midedge NP 1 ARGS ${PLATE} ${MIDEDGE})
# The same load on the nonlinear path as linear_large_deflection's below: no warning (it is
# -model_linear's).
advice_case(clean_nonlinear_large_deflection NP 1 ARGS ${PLATE} -model_linear false
            -load_pressure 0.1)

# The hinge model where nu matters.
advice_case(hinge_nu_curved NP 1 CODES hinge_nu_curved
            MATCH "the shell is curved \\(radius of curvature about [0-9.]+, span\\^2/\\(R t\\) = [0-9.]+\\)[^\n]*effective Poisson ratio of -1/3"
            ARGS ${SHELL} ${HINGE})
foreach(np 1 2)
  advice_case(hinge_nu_free_edge_np${np} NP ${np} CODES hinge_nu_free_edge
              MATCH "3 of the boundary's length 4 is free"
              ARGS ${PLATE} ${HINGE} -bc_clamped left)
  advice_case(hinge_nu_curved_support_np${np} NP ${np} CODES hinge_nu_curved_support
              MATCH "pinned\\) edge is curved \\(it turns by 6.28 rad[^\n]*disk then deflects 1.72 times"
              ARGS ${DISK} ${HINGE})
endforeach()
advice_case(hinge_nu_inplane_traction NP 1 CODES hinge_nu_inplane
            MATCH "loaded in its plane \\(-load_traction\\)" ARGS ${PLATE} ${HINGE}
            -load_traction 1e-4,0,0)
advice_case(hinge_nu_inplane_displace NP 1 CODES hinge_nu_inplane
            MATCH "loaded in its plane \\(-bc_displace_right\\)" ARGS ${PLATE} ${HINGE}
            -bc_clamped left -bc_pinned top,bottom -bc_displace right
            -bc_displace_right -1e-6,0,0)

# Meshes the hinge and the averaged mid-edge models fail on, found from the triangles' angles
# and the neighbours' symmetry (the mesh files' names play no part): meshes/square_structured.geo
# (one diagonal direction, n = 16) and tests/meshes/square_alternating.geo (alternating).
set(STRUCTURED -mesh_file ${MESHES}/square_structured.geo)
set(ALTERNATING -mesh_file ${PROJECT_SOURCE_DIR}/tests/meshes/square_alternating.geo)
advice_case(structured_hinge NP 1 CODES structured_mesh
            MATCH "100 % of the triangles are right-angled" ARGS ${PLATE} ${HINGE} ${STRUCTURED})
advice_case(structured_hinge_alternating NP 1 CODES structured_mesh
            MATCH "100 % of the triangles are right-angled" ARGS ${PLATE} ${HINGE} ${ALTERNATING})
foreach(np 1 2)
  advice_case(structured_midedge_alternating_np${np} NP ${np} CODES structured_mesh
              MATCH "6[0-9] % of the interior edges join mirror-image triangles"
              ARGS ${PLATE} ${MIDEDGE} ${ALTERNATING})
endforeach()
# midedge with the diagonals one way, morley on alternating diagonals: right, no warning.
advice_case(clean_structured_midedge NP 1 ARGS ${PLATE} ${MIDEDGE} ${STRUCTURED})
advice_case(clean_alternating_morley NP 1 ARGS ${PLATE} ${ALTERNATING})

# Slivers (meshes/square_sliver.geo: a strip of aspect ratio about 1e3) with the hinge model;
# the morley model is right on them (tests/verification sliver_ss_morley) and is not warned.
foreach(np 1 2)
  advice_case(sliver_np${np} NP ${np} CODES sliver
              MATCH "sliver triangle\\(s\\) \\(longest edge over smallest altitude above 30. the worst [0-9.e+]+, gmsh element [0-9]+\\)"
              ARGS ${PLATE} ${HINGE} -mesh_file ${MESHES}/square_sliver.geo)
endforeach()
advice_case(sliver_midedge NP 1 CODES sliver ARGS ${PLATE} ${MIDEDGE}
            -mesh_file ${MESHES}/square_sliver.geo)
advice_case(clean_sliver_morley NP 1 ARGS ${PLATE} -mesh_file ${MESHES}/square_sliver.geo)

# Thickness: a tenth of the span (the plate, t = 0.2) or of the curvature radius (the shell,
# t = 0.15 on R = 1, also 0.15 of its span).
advice_case(thick_plate NP 1 CODES thick MATCH "the thickness 0.2 is 0.2 times the span \\(1\\)"
            ARGS ${PLATE} -material_thickness 0.2)
advice_case(thick_shell NP 1 CODES thick
            MATCH "the thickness 0.15 is 0.15 times the span \\(1\\) and 0.1[0-9]* times the radius of curvature"
            ARGS ${SHELL} -material_thickness 0.15)

# The bending boundary layer: the shell with h = 0.25 against sqrt(R t) = 0.22.
advice_case(boundary_layer NP 1 CODES boundary_layer
            MATCH "too coarse for the shell's bending boundary layer[^\n]*sqrt\\(R t\\) = 0.2"
            ARGS ${SHELL} -mesh_size 0.25)

# Nothing to solve: the whole surface pinned.
advice_case(all_held NP 1 CODES all_held MATCH "every displacement of the mesh is held"
            ARGS ${PLATE} -bc_pinned plate)

# After the solve: -model_linear past small-deflection theory, by the deflection (q = 0.1:
# w = 0.14 t on this coarse mesh), and by the deflection and the rotation (q = 10: w = 14 t,
# 0.4 rad).
foreach(np 1 2)
  advice_case(linear_large_deflection_np${np} NP ${np} CODES linear_large_deflection
              MATCH "-model_linear assumes small deflections, but the solution has a deflection .w. of [0-9.e-]+ = 0.1[0-9]* t \\(above t/10\\),"
              ARGS ${PLATE} -load_pressure 0.1)
endforeach()
advice_case(linear_large_rotation NP 1 CODES linear_large_deflection
            MATCH "= 1[0-9.]* t \\(above t/10\\) and normals turning by 0.[0-9]+ rad \\(above 0.05\\)"
            ARGS ${PLATE} -load_pressure 10)

# The default bending model is morley: -help says so.
set(cmd $<TARGET_FILE:thinshell_exe> -help)
string(REPLACE ";" "|" cmd "${cmd}")
add_test(NAME advice_default_model_help
         COMMAND ${CMAKE_COMMAND} -DCMD=${cmd} -DEXIT_CODE=0
                 "-DMATCH=-model_bending <now morley : formerly morley>[^\n]*morley = the default"
                 -P ${EXPECT})
set_tests_properties(advice_default_model_help PROPERTIES LABELS advice TIMEOUT 60)
