// Collective helpers of the parallel mesh input (parallel_input.cpp): block distributions, a
// sparse all-to-all of trivially copyable records, questions answered by other ranks, and the
// first rank's error raised on all. Internal to the mesh layer.
#pragma once

#include "thinshell/petsc_compat.hpp"

#include <petscsys.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace thinshell::mesh_exchange {

// The first item of rank r's block, n items over size ranks in contiguous blocks.
inline std::int64_t block_begin(std::int64_t n, int size, int r) {
  return n * r / size;
}

// The rank whose block (of n items over size ranks) holds item i.
inline int block_owner(std::int64_t n, int size, std::int64_t i) {
  int r =
      static_cast<int>(std::min<std::int64_t>(size - 1, i * size / std::max<std::int64_t>(n, 1)));
  while (r > 0 && block_begin(n, size, r) > i)
    --r;
  while (r + 1 < size && block_begin(n, size, r + 1) <= i)
    ++r;
  return r;
}

// Every rank sends send[q] to rank q and receives, by source rank, what was sent to it.
template <class T>
inline PetscErrorCode exchange(MPI_Comm comm, const std::vector<std::vector<T>> &send,
                               std::vector<std::vector<T>> &recv) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  std::vector<int> sc(size), rc(size), sd(size + 1, 0), rd(size + 1, 0);
  // Past MPI's int counts (2 GB a rank) on any rank: an error on every rank, decided together.
  constexpr std::int64_t kMax = std::numeric_limits<int>::max();
  std::int64_t stotal = 0;
  for (int q = 0; q < size; ++q) {
    const std::int64_t bytes = static_cast<std::int64_t>(send[q].size() * sizeof(T));
    stotal += bytes;
    sc[q] = static_cast<int>(std::min(bytes, kMax));
  }
  PetscCallMPI(MPI_Alltoall(sc.data(), 1, MPI_INT, rc.data(), 1, MPI_INT, comm));
  std::int64_t rtotal = 0;
  for (int q = 0; q < size; ++q)
    rtotal += rc[q];
  int too_big = stotal > kMax || rtotal > kMax;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &too_big, 1, MPI_INT, MPI_MAX, comm));
  PetscCheck(!too_big, comm, PETSC_ERR_SUP,
             "mesh input: a rank would send or receive more than 2 GB in one exchange; run on "
             "more ranks");
  for (int q = 0; q < size; ++q)
    sd[q + 1] = sd[q] + sc[q];
  for (int q = 0; q < size; ++q)
    rd[q + 1] = rd[q] + rc[q];
  std::vector<char> sbuf(sd[size]), rbuf(rd[size]);
  for (int q = 0; q < size; ++q)
    if (sc[q]) std::memcpy(&sbuf[sd[q]], send[q].data(), sc[q]);
  PetscCallMPI(MPI_Alltoallv(sbuf.data(), sc.data(), sd.data(), MPI_BYTE, rbuf.data(), rc.data(),
                             rd.data(), MPI_BYTE, comm));
  std::vector<char>().swap(sbuf);
  recv.assign(size, {});
  for (int q = 0; q < size; ++q) {
    recv[q].resize(rc[q] / sizeof(T));
    if (rc[q]) std::memcpy(static_cast<void *>(recv[q].data()), &rbuf[rd[q]], rc[q]);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

// out[i] = answer(keys[i]), answered by rank dest[i]. Collective.
template <class K, class V, class F>
PetscErrorCode ask(MPI_Comm comm, const std::vector<K> &keys, const std::vector<int> &dest,
                   F answer, std::vector<V> &out) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  std::vector<std::vector<K>> req(size), got;
  std::vector<std::vector<std::size_t>> where(size);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    req[dest[i]].push_back(keys[i]);
    where[dest[i]].push_back(i);
  }
  PetscCall(exchange(comm, req, got));
  std::vector<std::vector<V>> ans(size), back;
  for (int q = 0; q < size; ++q)
    for (const K &k : got[q])
      ans[q].push_back(answer(k));
  PetscCall(exchange(comm, ans, back));
  out.resize(keys.size());
  for (int q = 0; q < size; ++q)
    for (std::size_t j = 0; j < where[q].size(); ++j)
      out[where[q][j]] = back[q][j];
  PetscFunctionReturn(PETSC_SUCCESS);
}

// begin[r] .. begin[r + 1] - 1: the contiguous numbers of the n items of each rank. Collective.
inline PetscErrorCode rank_begins(MPI_Comm comm, PetscInt n, std::vector<PetscInt> &begin) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  std::vector<PetscInt> counts(size);
  PetscCallMPI(MPI_Allgather(&n, 1, MPIU_INT, counts.data(), 1, MPIU_INT, comm));
  begin.assign(size + 1, 0);
  for (int r = 0; r < size; ++r)
    begin[r + 1] = begin[r] + counts[r];
  PetscFunctionReturn(PETSC_SUCCESS);
}

// The first rank's error (if any rank has one) raised on every rank. Collective.
inline PetscErrorCode raise_any(MPI_Comm comm, const std::string &error) {
  PetscMPIInt rank, size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  int mine = error.empty() ? size : rank, first = size;
  PetscCallMPI(MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm));
  if (first == size) PetscFunctionReturn(PETSC_SUCCESS);
  std::string msg = error;
  int len = static_cast<int>(msg.size());
  PetscCallMPI(MPI_Bcast(&len, 1, MPI_INT, first, comm));
  msg.resize(len);
  PetscCallMPI(MPI_Bcast(msg.data(), len, MPI_CHAR, first, comm));
  SETERRQ(comm, PETSC_ERR_USER_INPUT, "%s", msg.c_str());
}

} // namespace thinshell::mesh_exchange
