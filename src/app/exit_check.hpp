// Whether every rank reached an error exit (src/app/app.cpp): an error on some ranks only (an
// internal check on one rank's data) leaves the others in a collective, where finalizing would
// wait for ever; the ranks that failed then abort the job instead.
#pragma once

#include <mpi.h>

#include <chrono>
#include <thread>

namespace thinshell {

/// A barrier on `comm` (a communicator of its own: no other collective may run there) given
/// `seconds` to complete; true when every rank of comm entered it in that time. Where it did not
/// complete, the barrier stays pending (the caller aborts).
inline bool all_ranks_failed(MPI_Comm comm, double seconds) {
  MPI_Request req;
  if (MPI_Ibarrier(comm, &req) != MPI_SUCCESS) return false;
  const double t0 = MPI_Wtime();
  int done = 0;
  while (!done && MPI_Wtime() - t0 < seconds) {
    MPI_Test(&req, &done, MPI_STATUS_IGNORE);
    if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done != 0;
}

} // namespace thinshell
