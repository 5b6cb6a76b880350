// The error exit's check (src/app/exit_check.hpp): true when every rank reaches it, false within
// its time when some rank does not (that rank is elsewhere: the job must be aborted, not
// finalized).
#include "app/exit_check.hpp"

#include <gtest/gtest.h>

using thinshell::all_ranks_failed;

TEST(ExitCheck, EveryRankThere) {
  MPI_Comm comm;
  MPI_Comm_dup(MPI_COMM_WORLD, &comm);
  EXPECT_TRUE(all_ranks_failed(comm, 30.0));
  MPI_Comm_free(&comm);
}

TEST(ExitCheck, OneRankAlone) {
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  if (size < 2) GTEST_SKIP() << "needs 2 ranks";
  MPI_Comm comm;
  MPI_Comm_dup(MPI_COMM_WORLD, &comm);
  if (rank == 0) {
    EXPECT_FALSE(all_ranks_failed(comm, 0.3)); // it gives up: no hang
  }
  // The other ranks complete rank 0's pending barrier afterwards, so the communicator can go.
  MPI_Barrier(MPI_COMM_WORLD);
  if (rank != 0) {
    MPI_Request req;
    MPI_Ibarrier(comm, &req);
    MPI_Wait(&req, MPI_STATUS_IGNORE);
  }
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Comm_free(&comm);
}
