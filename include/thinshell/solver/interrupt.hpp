// SIGINT and SIGTERM end a run cleanly: once the output folder is open the handlers only record
// the signal (async-signal-safe), which the solver polls collectively between Newton iterations
// and after each saved load step; before that (meshing a .geo, partitioning, setting up: nothing
// is saved yet, and gmsh's meshing of a huge mesh does not poll) they end the process at once,
// with a message, exit status 128 + the signal.
#pragma once

#include "thinshell/petsc_compat.hpp"

#include <petscsys.h>

namespace thinshell {

/// Install the handlers of SIGINT and SIGTERM (replacing PETSc's). Call after PetscInitialize.
void install_interrupt_handlers();

/// on: a signal from now on ends the process at once (and one received before does now); off: it
/// is recorded for interrupt_requested. On from install_interrupt_handlers.
void interrupt_at_once(bool on);

/// The signal received by any rank so far (the largest number), 0 when none. Collective.
PetscErrorCode interrupt_requested(MPI_Comm comm, int *signal);

/// The name of a signal number ("SIGINT", "SIGTERM", or "signal N").
const char *signal_name(int signal);

} // namespace thinshell
