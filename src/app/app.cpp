#include "thinshell/app/app.hpp"

#include "thinshell/case/case.hpp"
#include "thinshell/mesh/local_mesh.hpp"

#include <petscviewer.h>

#include <cstring>
#include <string>
#include <vector>

namespace thinshell {

namespace {

const char kHelp[] =
    "thinshell: statics of thin elastic plates and shells (Kirchhoff-Love) on PETSc.\n"
    "Usage: mpiexec -n N thinshell CASE.yaml [options]\n"
    "The case file is a YAML file of PETSc options (nested keys join with '_'); options on the\n"
    "command line override it. Every thinshell option is listed below with its default.\n";

// User input errors print one line from rank 0; anything else gets PETSc's traceback.
PetscErrorCode error_handler(MPI_Comm comm, int line, const char *fun, const char *file,
                             PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx) {
  if (n == PETSC_ERR_USER_INPUT) {
    if (p == PETSC_ERROR_INITIAL) {
      PetscMPIInt rank = 0;
      if (comm != MPI_COMM_NULL) MPI_Comm_rank(comm, &rank);
      if (rank == 0) std::fprintf(stderr, "thinshell: error: %s\n", mess);
      std::fflush(stderr);
    }
    return n;
  }
  return PetscTraceBackErrorHandler(comm, line, fun, file, n, p, mess, ctx);
}

bool is_case_file(const char *arg) {
  if (!arg || arg[0] == '-') return false;
  const std::size_t n = std::strlen(arg);
  return (n > 5 && std::strcmp(arg + n - 5, ".yaml") == 0) ||
         (n > 4 && std::strcmp(arg + n - 4, ".yml") == 0);
}

PetscErrorCode run_case(MPI_Comm comm, const std::string &case_file, int argc, char **argv) {
  PetscFunctionBeginUser;
  PetscCall(insert_case_file(comm, case_file, argc, argv));
  Case c;
  PetscCall(read_case(comm, case_file, argc, argv, c));
  PetscBool help = PETSC_FALSE;
  PetscCall(PetscOptionsHasHelp(nullptr, &help));
  if (help) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(check_unused_options(comm, false));
  PetscCheck(!c.mesh.file.empty(), comm, PETSC_ERR_USER_INPUT,
             "no mesh: give -mesh_file FILE (.msh or .geo), or mesh: {file: FILE} in the case "
             "file%s%s", case_file.empty() ? "" : " ", case_file.c_str());

  LocalMesh mesh;
  MeshReadOptions ropts;
  ropts.mesh_size = c.mesh.size;
  PetscCall(load_local_mesh(comm, c.mesh.file, ropts, c.mesh.partition, mesh));
  if (c.mesh.view) {
    PetscCall(view_mesh(mesh, PETSC_VIEWER_STDOUT_(comm)));
    PetscCall(check_unused_options(comm, true));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(check_unused_options(comm, true));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace

int run(int argc, char **argv) {
  // The case file is the first argument that is not an option; PETSc sees the rest.
  std::string case_file;
  std::vector<char *> args;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && case_file.empty() && is_case_file(argv[i]) &&
        (i == 1 || argv[i - 1][0] != '-' || is_case_file(argv[i]))) {
      case_file = argv[i];
      continue;
    }
    args.push_back(argv[i]);
  }
  int pargc = static_cast<int>(args.size());
  args.push_back(nullptr);
  char **pargv = args.data();
  if (PetscInitialize(&pargc, &pargv, nullptr, kHelp)) return 1;
  PetscPushErrorHandler(error_handler, nullptr);
  const PetscErrorCode ierr = run_case(PETSC_COMM_WORLD, case_file, pargc, pargv);
  PetscPopErrorHandler();
  if (ierr) {
    // Unused-option warnings at finalize would only repeat the error.
    PetscOptionsSetValue(nullptr, "-options_left", "0");
  }
  PetscFinalize();
  return ierr == 0 ? 0 : ierr == PETSC_ERR_USER_INPUT ? 2 : 1;
}

} // namespace thinshell
