#include "thinshell/solver/interrupt.hpp"

#include <csignal>
#include <cstdio>

namespace thinshell {

namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void on_signal(int sig) {
  g_signal = sig;
}

} // namespace

void install_interrupt_handlers() {
  struct sigaction sa = {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART; // system calls go on; the solver polls the flag
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

PetscErrorCode interrupt_requested(MPI_Comm comm, int *signal) {
  int mine = static_cast<int>(g_signal);
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(&mine, signal, 1, MPI_INT, MPI_MAX, comm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

const char *signal_name(int signal) {
  static char buf[32];
  if (signal == SIGINT) return "SIGINT";
  if (signal == SIGTERM) return "SIGTERM";
  std::snprintf(buf, sizeof buf, "signal %d", signal);
  return buf;
}

} // namespace thinshell
