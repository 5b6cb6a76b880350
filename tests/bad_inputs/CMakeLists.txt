# The corpus of bad inputs (issue 6): each case file under cases/ breaks the good case one way.
# Each must exit non-zero with exactly one "thinshell: error:" line from rank 0 (on 1 and 2
# ranks) whose text names what is wrong, no PETSc traceback, no core dump, no hang (TIMEOUT),
# and leave the output folder untouched.

set(BAD_CASES ${CMAKE_CURRENT_SOURCE_DIR}/cases)
set(BAD_RUN ${CMAKE_CURRENT_BINARY_DIR}/runs)
set(BAD_NOISE "PETSC ERROR|[Cc]ore dumped|WARNING! There are options you set|Segmentation")

set(GOOD ${BAD_CASES}/good.yaml)
# The keywords of thinshell_test() (tests/cmake/ThinshellTest.cmake) every test here shares, and
# the start of the one error line every MATCH looks for.
set(BAD LABELS bad_inputs e2e TIMEOUT 60 WORKDIR ${CMAKE_BINARY_DIR} REJECT "${BAD_NOISE}"
        COUNT_REGEX "thinshell: error:" COUNT 1)
set(ERROR "thinshell: error: [^\n]*")

# thinshell_bad(NAME EXIT_CODE rc ARGS case options... MATCH regex [OUTPUT_AFTER NO_TMP]): the
# tests bad_NAME_np1 and bad_NAME_np2, written into runs/NAME_npN, which must stay empty
# (OUTPUT_AFTER NO_TMP: hold no temporary file).
function(thinshell_bad name)
  foreach(np 1 2)
    thinshell_test(bad_${name}_np${np} NP ${np} OUTPUT ${BAD_RUN}/${name}_np${np}
                   OUTPUT_AFTER EMPTY ${BAD} ${ARGN})
  endforeach()
endfunction()

thinshell_bad(missing_mesh EXIT_CODE 2 ARGS ${BAD_CASES}/missing_mesh.yaml
  MATCH "${ERROR}mesh file '[^']*no_such_mesh.msh' does not exist")
# A .geo whose uniform mesh at -mesh_size gmsh could not make in the memory there (the unit
# square at 1e-5: 2.3e10 triangles): an error at once, from a coarse trial mesh's area, not
# gmsh meshing until killed. With -memory_limit 1 also a size that would fit 24 GB (9e-4: 2.9e6
# triangles, 2.3 GB).
thinshell_bad(mesh_too_fine EXIT_CODE 2 ARGS ${PROJECT_SOURCE_DIR}/examples/plate_clamped.yaml
  -mesh_size 1e-5
  MATCH "${ERROR}square.geo': at -mesh_size 1e-05 its surface .area 1. would have about 2.3[0-9]*e.10 triangles. gmsh needs about [0-9.]* GB [^\n]* give -mesh_size above")
thinshell_bad(mesh_too_fine_limit EXIT_CODE 2 ARGS ${PROJECT_SOURCE_DIR}/examples/plate_clamped.yaml
  -mesh_size 9e-4 -memory_limit 1
  MATCH "${ERROR}square.geo': at -mesh_size 0.0009 its surface .area 1. would have about 2.85[0-9]*e.06 triangles. gmsh needs about 2.28[0-9]* GB [^\n]* more than its 1 GB")
thinshell_bad(not_a_mesh EXIT_CODE 2 ARGS ${BAD_CASES}/not_a_mesh.yaml
  MATCH "${ERROR}not_a_mesh.msh' is not a gmsh mesh")
thinshell_bad(truncated EXIT_CODE 2 ARGS ${BAD_CASES}/truncated.yaml
  MATCH "${ERROR}truncated.msh'.*truncated or corrupt")
thinshell_bad(quads EXIT_CODE 2 ARGS ${BAD_CASES}/quads.yaml
  MATCH "${ERROR}not 3-node triangles: 2 Quadrilateral.*Recombine")
thinshell_bad(zero_area EXIT_CODE 2 ARGS ${BAD_CASES}/zero_area.yaml
  MATCH "${ERROR}zero-area triangle.*element tag")
thinshell_bad(duplicate_triangle EXIT_CODE 2 ARGS ${BAD_CASES}/duplicate_triangle.yaml
  MATCH "${ERROR}1 duplicate triangle.s. .two triangles on the same three nodes.: gmsh elements 41 and 43")
thinshell_bad(moebius EXIT_CODE 2 ARGS ${BAD_CASES}/moebius.yaml
  MATCH "${ERROR}cannot be oriented.*Moebius")
thinshell_bad(no_triangles EXIT_CODE 2 ARGS ${BAD_CASES}/no_triangles.yaml
  MATCH "${ERROR}lines_only.msh' has no triangles")
thinshell_bad(unknown_group EXIT_CODE 2 ARGS ${BAD_CASES}/unknown_group.yaml
  MATCH "${ERROR}option -bc_clamped: [^\n]*no physical group 'boundry'. its groups are: bottom, boundary, center, left, plate, right, top")
thinshell_bad(zero_thickness EXIT_CODE 2 ARGS ${BAD_CASES}/zero_thickness.yaml
  MATCH "${ERROR}-material_thickness: the thickness must be positive, got 0")
thinshell_bad(negative_E EXIT_CODE 2 ARGS ${BAD_CASES}/negative_E.yaml
  MATCH "${ERROR}-material_E: Young's modulus must be positive, got -1.092e")
thinshell_bad(nu_half EXIT_CODE 2 ARGS ${BAD_CASES}/nu_half.yaml
  MATCH "${ERROR}-material_nu: the Poisson ratio must lie in \\(-1, 0.5\\), got 0.5")
thinshell_bad(nu_below EXIT_CODE 2 ARGS ${BAD_CASES}/nu_below.yaml
  MATCH "${ERROR}-material_nu: [^\n]*got -1.2")
thinshell_bad(unknown_model EXIT_CODE 2 ARGS ${BAD_CASES}/unknown_model.yaml
  MATCH "${ERROR}option -model_bending: unknown value 'kirchhoff'. known: hinge, midedge, morley, none")
thinshell_bad(misspelled EXIT_CODE 2 ARGS ${BAD_CASES}/misspelled.yaml
  MATCH "${ERROR}unknown or unused option\\(s\\): -load_presure")
thinshell_bad(malformed_number EXIT_CODE 2 ARGS ${BAD_CASES}/malformed_number.yaml
  MATCH "${ERROR}option -load_pressure: '1.0e-4.5' is not a number")
# (-output in the case file itself: no runs/ folder to check.)
foreach(np 1 2)
  thinshell_test(bad_unwritable_output_np${np} NP ${np} ${BAD} EXIT_CODE 2
    ARGS ${BAD_CASES}/unwritable_output.yaml
    MATCH "${ERROR}output folder '/dev/null/thinshell' cannot be written")
endforeach()
thinshell_bad(probe_off_surface EXIT_CODE 2 ARGS ${BAD_CASES}/probe_off_surface.yaml
  MATCH "${ERROR}probe 'center' at \\(0.5, 0.5, 0.3\\) is 0.3 from the surface [^\n]*nearest surface point \\(0.5, 0.5, 0\\)")
# Not enough memory for the direct solver: stops before assembly, says what to try.
thinshell_bad(memory_limit EXIT_CODE 2 ARGS ${GOOD} -memory_limit 0.001
  MATCH "${ERROR}not enough memory: the run would need about [0-9.e+-]+ GB [^\n]*0.001 GB is the limit \\(-memory_limit\\). try the iterative solver[^\n]*-solver iterative")
# A linear-solver path that does not exist: one line with the known ones.
# Not bad input but a linear solve that fails (3 CG iterations allowed) on a linear model: one
# clear error naming the solver, at the full load (no cutbacks: a smaller load would fail the
# same), exit 1; the output folder holds the run's summary (no converged step).
thinshell_bad(linear_solve_fails EXIT_CODE 1 OUTPUT_AFTER NO_TMP
  ARGS ${GOOD} -model_linear true -solver iterative -ksp_max_it 3
  MATCH "${ERROR}the linear solver \\(iterative: cg \\+ fieldsplit\\) did not converge \\(DIVERGED_ITS after 3 iteration.s.\\) at load factor 1. the model is linear, so a smaller load would not help.*-solver direct")
# Arc-length whose tangent solve fails (3 Krylov iterations allowed): one clear error naming the
# solve, the reason and the solver, exit 1 (it was a PETSc traceback).
thinshell_bad(arclength_tangent_fails EXIT_CODE 1 OUTPUT_AFTER NO_TMP
  ARGS ${GOOD} -load_control arclength -solver iterative -ksp_max_it 3
  MATCH "${ERROR}arc-length: the solve for the path's tangent at load factor 0 did not converge \\(DIVERGED_ITS after 3 iteration.s., iterative: minres \\+ fieldsplit[^)]*\\). 0 converged step.s. are saved[^\n]*-solver direct")
# A linear shell too thin for double precision (the solution's recomputed residual stays above
# the stopping test, whatever the refinement): one error that says so and what would accept it,
# exit 1, at once (it was 8 cutbacks of the load, which cannot help a linear model, and advice
# about load steps).
thinshell_bad(hemisphere_too_thin EXIT_CODE 1 OUTPUT_AFTER NO_TMP
  ARGS ${BAD_CASES}/hemisphere_too_thin.yaml -solver direct
  MATCH "${ERROR}met its own test \\(CONVERGED_ITS after 1 iteration.s.\\) at load factor 1, but the residual recomputed from its solution[^\n]*round-off[^\n]*a smaller load would not help. 0 converged step.s. are saved[^\n]*-snes_rtol")
# A linear plate that no support holds: the same check, with the mechanism named.
thinshell_bad(free_plate EXIT_CODE 1 OUTPUT_AFTER NO_TMP
  ARGS ${BAD_CASES}/free_plate.yaml -solver direct
  MATCH "${ERROR}at load factor 1, but the residual recomputed from its solution[^\n]*the stiffness is singular: a mechanism[^\n]*-bc_")
# A misspelled SLEPc option of the stability check (read at the first step's check, not before):
# the same one line as any misspelled option.
thinshell_bad(stability_option_misspelled EXIT_CODE 2 OUTPUT_AFTER NO_TMP
  ARGS ${GOOD} -solver iterative -stability_iterative true -stability_eps_tyep jd
  MATCH "${ERROR}unknown or unused option\\(s\\): -stability_eps_tyep")
thinshell_bad(stability_modes_zero EXIT_CODE 2 ARGS ${GOOD} -stability_modes 0
  MATCH "${ERROR}option -stability_modes")
thinshell_bad(solver_value EXIT_CODE 2 ARGS ${GOOD} -solver mumps
  MATCH "${ERROR}option -solver: unknown value 'mumps'. known: auto, direct, iterative")
# auto's bound on the direct path: a negative number of unknowns.
thinshell_bad(negative_direct_max_unknowns EXIT_CODE 2 ARGS ${GOOD} -solver_direct_max_unknowns -5
  MATCH "${ERROR}option -solver_direct_max_unknowns: -5 is negative \\(expected a number of unknowns >= 0, 0 for no bound but the memory\\)")
# A case file that is not YAML, or YAML that is not a mapping of options: one line naming the
# file and the YAML problem with its line (PETSc alone says only "YAML parser loading error").
# (No unbalanced square bracket in MATCH: CMake would then not split the arguments after it.)
thinshell_bad(malformed_yaml EXIT_CODE 2 ARGS ${BAD_CASES}/malformed_yaml.yaml
  MATCH "${ERROR}case file '[^']*malformed_yaml.yaml' is not valid YAML: did not find expected .,. or ... at line 4, column 1 .while parsing a flow sequence at line 3.")
thinshell_bad(yaml_not_mapping EXIT_CODE 2 ARGS ${BAD_CASES}/yaml_not_mapping.yaml
  MATCH "${ERROR}case file '[^']*yaml_not_mapping.yaml' is YAML that PETSc cannot read as options \\(Unsupported YAML node type: expected mapping\\)")
thinshell_bad(output_resultants_not_bool EXIT_CODE 2 ARGS ${GOOD} -output_resultants maybe
  MATCH "${ERROR}option -output_resultants: 'maybe' is not a boolean \\(expected true or false\\)")
# -accuracy (issue 13): it remeshes a .geo or splits a .msh (not a converted .h5), needs a positive relative target, probes to estimate
# and a refinement factor above 1; each is one line before anything is written.
thinshell_bad(accuracy_mesh_file EXIT_CODE 2
  ARGS ${GOOD} -accuracy 1e-3 -mesh_file ${PROJECT_SOURCE_DIR}/tests/meshes/square.h5
  MATCH "${ERROR}option -accuracy needs a .geo mesh [^\n]*or a .msh [^\n]*square.h5'. give the .geo or .msh it was made from")
thinshell_bad(accuracy_zero EXIT_CODE 2 ARGS ${GOOD} -accuracy 0
  MATCH "${ERROR}option -accuracy: the target must be a relative error in \\(0, 1\\), such as 1e-3. got 0")
thinshell_bad(accuracy_negative EXIT_CODE 2 ARGS ${GOOD} -accuracy -1e-3
  MATCH "${ERROR}option -accuracy: the target must be a relative error in \\(0, 1\\), such as 1e-3. got -0.001")
thinshell_bad(accuracy_no_probes EXIT_CODE 2
  ARGS ${BAD_CASES}/accuracy_no_probes.yaml -accuracy 1e-3
  MATCH "${ERROR}option -accuracy estimates the error of the probes, but the case has none. add -probe NAME")
thinshell_bad(accuracy_refine EXIT_CODE 2 ARGS ${GOOD} -accuracy 1e-3 -accuracy_refine 1
  MATCH "${ERROR}option -accuracy_refine: the refinement factor must lie in \\(1, 4. [^\n]*got 1")
