// The case file: a YAML mapping of options, checked with libyaml (so that a malformed file is one
// error naming its problem and line) and inserted below the command line.
#include "thinshell/case/case.hpp"

#include <yaml.h>

#include <cstdio>
#include <sstream>
#include <string>

namespace thinshell {

namespace {

// Parse the case file with libyaml (the parser PETSc's YAML reader uses) and describe its first
// error, "" when it parses: PETSc itself only says "YAML parser loading error".
std::string yaml_problem(const std::string &path) {
  FILE *f = std::fopen(path.c_str(), "rb");
  if (!f) return "it cannot be read";
  yaml_parser_t parser;
  if (!yaml_parser_initialize(&parser)) {
    std::fclose(f);
    return "the YAML parser could not start";
  }
  yaml_parser_set_input_file(&parser, f);
  std::string problem;
  for (bool done = false; !done;) {
    yaml_event_t event;
    if (!yaml_parser_parse(&parser, &event)) {
      std::ostringstream msg;
      msg << (parser.problem ? parser.problem : "YAML syntax error") << " at line "
          << parser.problem_mark.line + 1 << ", column " << parser.problem_mark.column + 1;
      if (parser.context)
        msg << " (" << parser.context << " at line " << parser.context_mark.line + 1 << ")";
      problem = msg.str();
      break;
    }
    done = event.type == YAML_STREAM_END_EVENT;
    yaml_event_delete(&event);
  }
  yaml_parser_delete(&parser);
  std::fclose(f);
  return problem;
}

// Keeps PETSc's first error message quiet, for a call whose failure becomes a user error.
PetscErrorCode quiet_handler(MPI_Comm, int, const char *, const char *, PetscErrorCode n,
                             PetscErrorType p, const char *mess, void *ctx) {
  if (p == PETSC_ERROR_INITIAL && mess) *static_cast<std::string *>(ctx) = mess;
  return n;
}

} // namespace

PetscErrorCode insert_case_file(MPI_Comm comm, const std::string &case_file, int argc,
                                char **argv) {
  PetscFunctionBeginUser;
  if (case_file.empty()) PetscFunctionReturn(PETSC_SUCCESS);
  {
    FILE *f = std::fopen(case_file.c_str(), "r");
    PetscCheck(f, comm, PETSC_ERR_USER_INPUT,
               "case file '%s' does not exist or cannot be read (usage: thinshell CASE.yaml "
               "[options])",
               case_file.c_str());
    std::fclose(f);
  }
  // Rank 0 parses the file; every rank learns the verdict.
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::string problem = rank == 0 ? yaml_problem(case_file) : std::string();
  int len = static_cast<int>(problem.size());
  PetscCallMPI(MPI_Bcast(&len, 1, MPI_INT, 0, comm));
  problem.resize(len);
  PetscCallMPI(MPI_Bcast(problem.data(), len, MPI_CHAR, 0, comm));
  PetscCheck(problem.empty(), comm, PETSC_ERR_USER_INPUT,
             "case file '%s' is not valid YAML: %s; a case file is a YAML mapping of options "
             "(key: value, nested keys, [a, b] lists)",
             case_file.c_str(), problem.c_str());
  // YAML that parses but that PETSc cannot take as options (e.g. a list at the top): its error
  // as a user error naming the file.
  std::string petsc_msg;
  PetscCall(PetscPushErrorHandler(quiet_handler, &petsc_msg));
  const PetscErrorCode ierr =
      PetscOptionsInsertFileYAML(comm, nullptr, case_file.c_str(), PETSC_TRUE);
  PetscCall(PetscPopErrorHandler());
  PetscCheck(ierr == PETSC_SUCCESS, comm, PETSC_ERR_USER_INPUT,
             "case file '%s' is YAML that PETSc cannot read as options (%s); a case file is a "
             "YAML mapping of options (key: value, nested keys, [a, b] lists)",
             case_file.c_str(), petsc_msg.empty() ? "no reason given" : petsc_msg.c_str());
  // The command line wins over the file: insert it again on top.
  if (argc > 1) PetscCall(PetscOptionsInsertArgs(nullptr, argc - 1, argv + 1));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
