// The io layer's shared internals (not a public header): the output files' names, rank-0 errors
// raised on every rank, HDF5 error handling and identifiers, the gather of per-rank data to
// rank 0, and the rank-independent name of an edge. Used by the writer (output.cpp) and the
// restart reader (restart.cpp).
#pragma once

#include "thinshell/mesh/local_mesh.hpp"

#include <hdf5.h>
#include <petscsys.h>

#include <cstdint>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace thinshell::io_detail {

namespace fs = std::filesystem;

inline constexpr const char *kH5Name = "solution.h5";
inline constexpr const char *kXdmfName = "solution.xdmf";
inline constexpr const char *kSummaryName = "summary.json";

inline std::string join(const std::string &dir, const char *name) {
  return (fs::path(dir) / name).string();
}

// ---------------------------------------------------------------------------------------------
// Errors decided on rank 0, raised everywhere.

/// Broadcast rank 0's error message (empty: none) and raise it on every rank with `code`;
/// `record`, when given, receives the message on every rank first.
inline PetscErrorCode raise_from_root(MPI_Comm comm, const std::string &root_error,
                                      PetscErrorCode code, std::string *record = nullptr) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  std::string msg = rank == 0 ? root_error : std::string();
  int len = static_cast<int>(msg.size());
  PetscCallMPI(MPI_Bcast(&len, 1, MPI_INT, 0, comm));
  if (len == 0) PetscFunctionReturn(PETSC_SUCCESS);
  msg.resize(static_cast<std::size_t>(len));
  PetscCallMPI(MPI_Bcast(msg.data(), len, MPI_CHAR, 0, comm));
  if (record) *record = msg;
  SETERRQ(comm, code, "%s", msg.c_str());
}

/// Silence HDF5's own error printing while alive; HDF5 failures become our messages.
class H5Quiet {
public:
  H5Quiet() {
    H5Eget_auto2(H5E_DEFAULT, &func_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~H5Quiet() { H5Eset_auto2(H5E_DEFAULT, func_, data_); }
  H5Quiet(const H5Quiet &) = delete;
  H5Quiet &operator=(const H5Quiet &) = delete;

private:
  H5E_auto2_t func_ = nullptr;
  void *data_ = nullptr;
};

inline herr_t collect_error(unsigned, const H5E_error2_t *e, void *data) {
  auto *out = static_cast<std::vector<std::string> *>(data);
  out->push_back(std::string(e->func_name ? e->func_name : "?") +
                 "(): " + (e->desc ? e->desc : ""));
  return 0;
}

/// One line: HDF5's messages may carry newlines (a ctime() stamp in its write errors).
inline std::string one_line(const std::string &s) {
  std::string out;
  for (char c : s) {
    const bool space = c == '\n' || c == '\r' || c == '\t' || c == ' ';
    if (space && (out.empty() || out.back() == ' ')) continue;
    out.push_back(space ? ' ' : c);
  }
  while (!out.empty() && out.back() == ' ')
    out.pop_back();
  return out;
}

/// The operating system's reason inside an HDF5 driver message ("error message = '...'"), if any.
inline std::string os_reason(const std::string &s) {
  const std::string key = "error message = '";
  const auto at = s.find(key);
  if (at == std::string::npos) return {};
  const auto end = s.find('\'', at + key.size());
  return end == std::string::npos ? std::string{}
                                  : s.substr(at + key.size(), end - at - key.size());
}

/// The operating system's reason (if HDF5 gives one), then the outermost and innermost messages
/// of HDF5's error stack (then cleared), on one line.
inline std::string h5_error_text() {
  std::vector<std::string> stack;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &stack);
  H5Eclear2(H5E_DEFAULT);
  if (stack.empty()) return "HDF5 error";
  std::string text = stack.size() == 1 ? stack.front() : stack.front() + " (" + stack.back() + ")";
  text = one_line(text);
  const std::string reason = os_reason(text);
  return reason.empty() ? text : reason + "; " + text;
}

/// Thrown inside the rank-0 HDF5 code; caught and turned into a message naming the file.
struct H5Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Set when HDF5 failed to write a file (h5_write_file) or to close one (its final flush failed,
/// e.g. on a disk that filled up between the room check and the write): HDF5 may then keep the
/// half-written file open and crash flushing it again at MPI_Finalize (or print "infinite loop
/// closing library" at exit), so that the run must end without finalizing (hdf5_left_unclean()).
inline bool &h5_unclean_flag() {
  static bool flag = false;
  return flag;
}

/// An HDF5 identifier closed on scope exit.
class H5Id {
public:
  H5Id(hid_t id, herr_t (*close)(hid_t), const std::string &what) : id_(id), close_(close) {
    if (id_ < 0) throw H5Failure(what + ": " + h5_error_text());
  }
  ~H5Id() {
    if (id_ >= 0) close_(id_);
  }
  H5Id(const H5Id &) = delete;
  H5Id &operator=(const H5Id &) = delete;
  operator hid_t() const { return id_; }
  /// Close now and report failure (closing a file flushes it).
  void close(const std::string &what) {
    const bool file = H5Iget_type(id_) == H5I_FILE;
    const herr_t status = close_(id_);
    id_ = -1;
    if (status < 0) {
      if (file) h5_unclean_flag() = true;
      throw H5Failure(what + ": " + h5_error_text());
    }
  }

private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

inline void h5_check(herr_t status, const std::string &what) {
  if (status < 0) throw H5Failure(what + ": " + h5_error_text());
}

// ---------------------------------------------------------------------------------------------
// Gathers to rank 0.

/// Gather `per` items per entry of every rank's `send` (send.size() == per * n_local) to rank 0,
/// in rank order. counts/displs (in entries, rank 0 only) are returned when asked for.
template <class T>
PetscErrorCode gather_to_root(MPI_Comm comm, const std::vector<T> &send, int per, MPI_Datatype type,
                              std::vector<T> &recv, std::vector<int> *counts_out = nullptr,
                              std::vector<int> *displs_out = nullptr) {
  PetscMPIInt rank, size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  int mine = static_cast<int>(send.size());
  std::vector<int> counts(rank == 0 ? size : 0), displs(rank == 0 ? size : 0);
  PetscCallMPI(MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm));
  std::size_t total = 0;
  for (int r = 0; r < static_cast<int>(counts.size()); ++r) {
    displs[r] = static_cast<int>(total);
    total += static_cast<std::size_t>(counts[r]);
  }
  PetscCheck(total <= static_cast<std::size_t>(std::numeric_limits<int>::max()), comm,
             PETSC_ERR_SUP, "output gather of %zu values exceeds the MPI count limit", total);
  recv.resize(total);
  PetscCallMPI(MPI_Gatherv(send.data(), mine, type, recv.data(), counts.data(), displs.data(), type,
                           0, comm));
  if (counts_out) {
    counts_out->resize(counts.size());
    displs_out->resize(counts.size());
    for (std::size_t r = 0; r < counts.size(); ++r) {
      (*counts_out)[r] = counts[r] / per;
      (*displs_out)[r] = displs[r] / per;
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/// Local edge e as its two vertices' rows of /geometry/coordinates (file order), smaller first:
/// the rank-independent name of an edge in solution.h5.
using FileEdge = std::pair<std::int64_t, std::int64_t>;
inline FileEdge file_edge(const LocalMesh &mesh, int e) {
  const std::int64_t a = mesh.file_index[mesh.edge_vertex[e][0]],
                     b = mesh.file_index[mesh.edge_vertex[e][1]];
  return {std::min(a, b), std::max(a, b)};
}

} // namespace thinshell::io_detail
