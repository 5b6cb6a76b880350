// SIGINT and SIGTERM end a run cleanly: the handlers only record the signal (async-signal-safe);
// the solver polls it collectively between Newton iterations and after each saved load step.
#pragma once

#include "thinshell/petsc_compat.hpp"

#include <petscsys.h>

namespace thinshell {

/// Install the handlers of SIGINT and SIGTERM (replacing PETSc's). Call after PetscInitialize.
void install_interrupt_handlers();

/// The signal received by any rank so far (the largest number), 0 when none. Collective.
PetscErrorCode interrupt_requested(MPI_Comm comm, int *signal);

/// The name of a signal number ("SIGINT", "SIGTERM", or "signal N").
const char *signal_name(int signal);

} // namespace thinshell
