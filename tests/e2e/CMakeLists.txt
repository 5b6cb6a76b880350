# End-to-end tests of the executable: build/thinshell run through mpiexec, its exit status and
# output checked by thinshell_test() (tests/cmake/ThinshellTest.cmake). They run in the build
# folder (WORKDIR to change it), from which the case file's relative mesh path does not resolve:
# only resolving it against the case file's folder finds it. Mesh counts are checked through the
# side curves of the unit square (1/h + 1 vertices on a side), which do not depend on gmsh's
# interior meshing.

set(E2E_CASES ${CMAKE_CURRENT_SOURCE_DIR}/cases)
set(E2E_MESHES ${PROJECT_SOURCE_DIR}/meshes)
set(E2E_TEST_MESHES ${PROJECT_SOURCE_DIR}/tests/meshes)

# The keywords every test here shares.
set(E2E LABELS e2e TIMEOUT 300 WORKDIR ${CMAKE_BINARY_DIR})

# A traceback or a PETSc warning about leftover options means an error path went wrong.
set(NOISE "PETSC ERROR|WARNING! There are options you set")

# The YAML case (mesh file relative to the case's folder, size 0.1) prints its statistics.
foreach(np 1 2)
  thinshell_test(e2e_view_yaml_np${np} ${E2E} NP ${np} ARGS ${E2E_CASES}/view.yaml
    MATCH "Mesh [^\n]*/meshes/square.geo.*vertices [0-9]+, triangles [0-9]+, edges [0-9]+, hinges [0-9]+, boundary edges 40.*Euler characteristic 1, components 1.*left +curve +11 vertices.*partition over ${np} rank"
    REJECT "${NOISE}")
endforeach()
thinshell_test(e2e_view_yaml_ranks_np2 ${E2E} NP 2 ARGS ${E2E_CASES}/view.yaml
  MATCH "rank 0: [1-9][0-9]* triangles, [1-9][0-9]* owned vertices, [1-9][0-9]* ghosts.*rank 1: [1-9][0-9]* triangles")

# The command line overrides the case file.
thinshell_test(e2e_override_mesh_size ${E2E} NP 1 ARGS ${E2E_CASES}/view.yaml -mesh_size 0.2
  MATCH "boundary edges 20.*left +curve +6 vertices" REJECT "${NOISE}")
thinshell_test(e2e_override_mesh_file ${E2E} NP 2
  ARGS ${E2E_CASES}/view.yaml -mesh_file ${E2E_MESHES}/disk.geo
  MATCH "Mesh [^\n]*/meshes/disk.geo.*boundary +curve.*center +points +1 vertices"
  REJECT "square|${NOISE}")
# A relative path on the command line is relative to the working directory.
thinshell_test(e2e_override_mesh_file_relative ${E2E} NP 1 WORKDIR ${PROJECT_SOURCE_DIR}
  ARGS ${E2E_CASES}/view.yaml -mesh_file meshes/disk.geo
  MATCH "Mesh meshes/disk.geo" REJECT "${NOISE}")
thinshell_test(e2e_option_before_case ${E2E} NP 1 ARGS -partition simple ${E2E_CASES}/view.yaml
  MATCH "left +curve +11 vertices" REJECT "${NOISE}")

# A misspelled option is an error that names it: one line from rank 0, exit status 2.
foreach(np 1 2)
  thinshell_test(e2e_typo_np${np} ${E2E} NP ${np} EXIT_CODE 2
    ARGS ${E2E_CASES}/view.yaml -mesh_sise 0.1
    MATCH "thinshell: error: unknown or unused option\\(s\\): -mesh_sise"
    COUNT_REGEX "thinshell: error:" COUNT 1 REJECT "${NOISE}")
endforeach()
thinshell_test(e2e_bad_choice ${E2E} NP 1 EXIT_CODE 2 ARGS ${E2E_CASES}/view.yaml -partition metsi
  MATCH "option -partition: unknown value 'metsi'. known: metis, ptscotch, simple" REJECT "${NOISE}")
thinshell_test(e2e_bad_number ${E2E} NP 1 EXIT_CODE 2 ARGS ${E2E_CASES}/view.yaml -mesh_size 0.1x
  MATCH "option -mesh_size: '0.1x' is not a number" REJECT "${NOISE}")
thinshell_test(e2e_missing_case ${E2E} NP 1 EXIT_CODE 2 ARGS no_such_case.yaml
  MATCH "case file 'no_such_case.yaml' does not exist" REJECT "${NOISE}")
thinshell_test(e2e_no_mesh ${E2E} NP 1 EXIT_CODE 2 ARGS -mesh_view
  MATCH "thinshell: error: no mesh: give -mesh_file" REJECT "${NOISE}")

# A bad mesh (read on rank 0 only) stops every rank with one line naming the file.
thinshell_test(e2e_bad_mesh_np2 ${E2E} NP 2 EXIT_CODE 2
  ARGS -mesh_file ${E2E_TEST_MESHES}/moebius.msh -mesh_view
  MATCH "thinshell: error: mesh '[^\n]*moebius.msh': the surface cannot be oriented"
  COUNT_REGEX "thinshell: error:" COUNT 1 REJECT "${NOISE}")
thinshell_test(e2e_missing_mesh ${E2E} NP 1 EXIT_CODE 2 ARGS -mesh_file no_such_mesh.msh -mesh_view
  MATCH "mesh file 'no_such_mesh.msh' does not exist" REJECT "${NOISE}")

# Parallel input: a converted mesh (-mesh_convert) viewed on 2 ranks has the .geo's counts and
# groups; what cannot be converted or read is one error naming the file.
set(E2E_PIN ${CMAKE_CURRENT_BINARY_DIR}/pin_view.h5)
thinshell_test(e2e_mesh_convert ${E2E} NP 2 ARGS ${E2E_CASES}/view.yaml -mesh_convert ${E2E_PIN}
  MATCH "wrote the mesh file [^ ]*pin_view.h5 .[0-9]+ vertices, [0-9]+ triangles"
  REJECT "${NOISE}" FIXTURE e2e_mesh_convert)
thinshell_test(e2e_mesh_convert_view_np2 ${E2E} NP 2 ARGS ${E2E_CASES}/view.yaml
  -mesh_file ${E2E_PIN} -mesh_view REQUIRES e2e_mesh_convert
  MATCH "Mesh [^\n]*pin_view.h5.*boundary edges 40.*Euler characteristic 1, components 1.*left +curve +11 vertices.*partition over 2 rank"
  REJECT "${NOISE}")
thinshell_test(e2e_mesh_convert_not_h5 ${E2E} NP 1 EXIT_CODE 2
  ARGS ${E2E_CASES}/view.yaml -mesh_convert out.msh
  MATCH "-mesh_convert 'out.msh': a thinshell mesh file's name ends in .h5"
  COUNT_REGEX "thinshell: error:" COUNT 1 REJECT "${NOISE}")
thinshell_test(e2e_mesh_convert_unwritable ${E2E} NP 2 EXIT_CODE 2
  ARGS ${E2E_CASES}/view.yaml -mesh_convert /no_such_folder/m.h5
  MATCH "cannot write the mesh file '/no_such_folder/m.h5'"
  COUNT_REGEX "thinshell: error:" COUNT 1 REJECT "${NOISE}")
thinshell_test(e2e_mesh_file_not_thinshell_np2 ${E2E} NP 2 EXIT_CODE 2
  ARGS ${E2E_CASES}/view.yaml -mesh_file ${PROJECT_SOURCE_DIR}/tests/meshes/not_a_mesh.msh.h5
  -mesh_view
  MATCH "mesh file '[^\n]*not_a_mesh.msh.h5': it does not exist or is not an HDF5 file"
  COUNT_REGEX "thinshell: error:" COUNT 1 REJECT "${NOISE}")

# -help lists the thinshell options with their defaults.
thinshell_test(e2e_help ${E2E} NP 1 ARGS -help
  MATCH "Usage: mpiexec -n N thinshell CASE.yaml.*-mesh_file.*-mesh_size <now 0.*-mesh_view.*-partition <now metis.*-material_E <now 1"
  REJECT "PETSC ERROR")
