#include "thinshell/solver/interrupt.hpp"

#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace thinshell {

namespace {

volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_setup = 1; // until the output folder is open: end at once

/// Write a constant string to stderr (async-signal-safe).
void say(const char *text) {
  std::size_t n = 0;
  while (text[n])
    ++n;
  const ssize_t ignored = write(STDERR_FILENO, text, n);
  (void)ignored;
}

/// End the process now (async-signal-safe: write and _exit only).
[[noreturn]] void end_in_setup(int sig) {
  say("thinshell: interrupted by ");
  say(sig == SIGINT ? "SIGINT" : "SIGTERM"); // the only two handled
  say(" during the setup (mesh, partition, assembly plan): nothing was solved or saved\n");
  _exit(128 + sig); // as a shell reports a process killed by the signal
}

extern "C" void on_signal(int sig) {
  g_signal = sig;
  if (g_setup) end_in_setup(sig);
}

} // namespace

void interrupt_at_once(bool on) {
  g_setup = on ? 1 : 0;
  if (on && g_signal) end_in_setup(static_cast<int>(g_signal));
}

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
