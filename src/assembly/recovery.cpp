// Patch recovery over the distributed mesh and the error estimate from it
// (thinshell/assembly/recovery.hpp, docs/theory/recovery.md).
#include "thinshell/assembly/recovery.hpp"

#include "thinshell/kernels/membrane.hpp"
#include "thinshell/kernels/recovery.hpp"
#include "thinshell/kernels/resultants.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace thinshell {

namespace {

using kernels::Vec3;

/// Sums per (vertex, region) slot added up over the ranks that hold the vertex. The slots of a
/// rank are those its triangles touch; the owner of a vertex also holds the slots the other
/// ranks touch, so that it sees every region at its vertices. reduce() leaves every copy of a
/// slot with the total over all ranks: the owner adds the others' parts to its own (in rank
/// order) and sends the total back, so every copy is the same to the bit.
class VertexSums {
public:
  struct Slot {
    int vertex = -1, region = -1;
  };

  PetscErrorCode setup(const LocalMesh &mesh) {
    PetscFunctionBeginUser;
    mesh_ = &mesh;
    const int nr = std::max<int>(1, static_cast<int>(mesh.surface_sets.size()));
    nregions_ = nr;
    for (std::size_t t = 0; t < mesh.tri.size(); ++t)
      for (int k = 0; k < 3; ++k)
        add_slot(mesh.tri[t][k], region(static_cast<int>(t)));
    // Ghost slots: announce their keys (global vertex, region) to the vertices' owners.
    std::vector<PetscInt> begin(mesh.size + 1, 0);
    for (int q = 0; q < mesh.size; ++q)
      begin[q + 1] = begin[q] + mesh.owned_per_rank[q];
    std::vector<std::vector<PetscInt>> keys(mesh.size);
    send_slots_.assign(mesh.size, {});
    for (std::size_t s = 0; s < slots_.size(); ++s) {
      const int v = slots_[s].vertex;
      if (v < mesh.num_owned) continue;
      const PetscInt g = mesh.global[v];
      const int q =
          static_cast<int>(std::upper_bound(begin.begin(), begin.end(), g) - begin.begin()) - 1;
      keys[q].push_back(g);
      keys[q].push_back(slots_[s].region);
      send_slots_[q].push_back(static_cast<int>(s));
    }
    std::vector<PetscInt> recv;
    std::vector<int> rcounts;
    PetscCall(exchange(keys, recv, rcounts, MPIU_INT));
    // The owner's slots for the received keys (new ones where its own triangles miss them).
    recv_slots_.assign(mesh.size, {});
    std::size_t at = 0;
    for (int q = 0; q < mesh.size; ++q)
      for (int i = 0; i < rcounts[q] / 2; ++i, at += 2) {
        const int v = static_cast<int>(recv[at] - mesh.owned_begin);
        const int r = static_cast<int>(recv[at + 1]);
        PetscCheck(v >= 0 && v < mesh.num_owned && r >= 0 && r < nregions_, PETSC_COMM_SELF,
                   PETSC_ERR_PLIB, "recovery: vertex %lld (region %d) is not owned by rank %d",
                   static_cast<long long>(recv[at]), r, mesh.rank);
        const int s = add_slot(v, r);
        recv_slots_[q].push_back(s);
      }
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  int region(int t) const { return mesh_->tri_surface.empty() ? 0 : mesh_->tri_surface[t]; }
  int slot(int vertex, int region) const {
    return index_[static_cast<std::size_t>(vertex) * nregions_ + region];
  }
  const std::vector<Slot> &slots() const { return slots_; }

  /// data: `width` values per slot; on return every slot holds its total over all ranks.
  PetscErrorCode reduce(std::vector<double> &data, int width) const {
    PetscFunctionBeginUser;
    const int nq = mesh_->size;
    std::vector<std::vector<double>> out(nq);
    for (int q = 0; q < nq; ++q)
      for (int s : send_slots_[q])
        out[q].insert(out[q].end(), data.begin() + s * width, data.begin() + (s + 1) * width);
    std::vector<double> in;
    std::vector<int> counts;
    PetscCall(exchange(out, in, counts, MPI_DOUBLE));
    std::size_t at = 0;
    for (int q = 0; q < nq; ++q)
      for (int s : recv_slots_[q])
        for (int c = 0; c < width; ++c)
          data[s * width + c] += in[at++];
    // The totals back to the ranks that sent parts.
    for (int q = 0; q < nq; ++q) {
      out[q].clear();
      for (int s : recv_slots_[q])
        out[q].insert(out[q].end(), data.begin() + s * width, data.begin() + (s + 1) * width);
    }
    PetscCall(exchange(out, in, counts, MPI_DOUBLE));
    at = 0;
    for (int q = 0; q < nq; ++q)
      for (int s : send_slots_[q])
        for (int c = 0; c < width; ++c)
          data[s * width + c] = in[at++];
    PetscFunctionReturn(PETSC_SUCCESS);
  }

private:
  int add_slot(int v, int r) {
    const std::size_t key = static_cast<std::size_t>(v) * nregions_ + r;
    if (index_.size() < static_cast<std::size_t>(mesh_->num_local()) * nregions_)
      index_.assign(static_cast<std::size_t>(mesh_->num_local()) * nregions_, -1);
    if (index_[key] < 0) {
      index_[key] = static_cast<int>(slots_.size());
      slots_.push_back({v, r});
    }
    return index_[key];
  }

  /// All-to-all of variable-length lists (out[q] to rank q); in: what every rank sent here, in
  /// rank order, counts[q] from rank q.
  template <class T>
  PetscErrorCode exchange(const std::vector<std::vector<T>> &out, std::vector<T> &in,
                          std::vector<int> &counts, MPI_Datatype type) const {
    PetscFunctionBeginUser;
    const int nq = mesh_->size;
    std::vector<int> scounts(nq), sdispl(nq + 1, 0), rdispl(nq + 1, 0);
    counts.assign(nq, 0);
    for (int q = 0; q < nq; ++q)
      scounts[q] = static_cast<int>(out[q].size());
    PetscCallMPI(MPI_Alltoall(scounts.data(), 1, MPI_INT, counts.data(), 1, MPI_INT, mesh_->comm));
    for (int q = 0; q < nq; ++q) {
      sdispl[q + 1] = sdispl[q] + scounts[q];
      rdispl[q + 1] = rdispl[q] + counts[q];
    }
    std::vector<T> flat(static_cast<std::size_t>(sdispl[nq]));
    for (int q = 0; q < nq; ++q)
      std::copy(out[q].begin(), out[q].end(), flat.begin() + sdispl[q]);
    in.assign(static_cast<std::size_t>(rdispl[nq]), T());
    PetscCallMPI(MPI_Alltoallv(flat.data(), scounts.data(), sdispl.data(), type, in.data(),
                               counts.data(), rdispl.data(), type, mesh_->comm));
    PetscFunctionReturn(PETSC_SUCCESS);
  }

  const LocalMesh *mesh_ = nullptr;
  int nregions_ = 1;
  std::vector<Slot> slots_;
  std::vector<int> index_; ///< per (local vertex, region): its slot or -1
  std::vector<std::vector<int>> send_slots_, recv_slots_;
};

Vec3 point(const LocalMesh &m, int v) {
  return {m.x[v][0], m.x[v][1], m.x[v][2]};
}

/// A patch whose corner angles fall short of a full turn by more than this fraction is open:
/// a boundary vertex (a curved shell's closed patch falls short by its Gaussian curvature times
/// a third of its area, well below this on any mesh that resolves the curvature).
constexpr double kOpenPatch = 0.05;

} // namespace

PetscErrorCode recover_fields(const LocalMesh &mesh, const std::vector<const Field *> &cells,
                              int with_corners, std::vector<CornerField> &corners,
                              std::vector<Field> &nodal) {
  static PetscLogEvent event = -1;
  PetscFunctionBeginUser;
  if (event < 0) {
    PetscClassId id;
    PetscCall(PetscClassIdRegister("thinshell recovery", &id));
    PetscCall(PetscLogEventRegister("Recovery", id, &event));
  }
  PetscCall(PetscLogEventBegin(event, 0, 0, 0, 0));
  corners.clear();
  nodal.clear();
  // The components fitted: a tensor's six of its upper triangle (the resultants are symmetric),
  // the others' all; full[f][i] is the fitted component of the field's value i.
  std::vector<std::vector<int>> fitted(cells.size()), full(cells.size());
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Field *f = cells[i];
    if (f->type == FieldType::Tensor) {
      fitted[i] = {0, 1, 2, 4, 5, 8};
      full[i] = {0, 1, 2, 1, 3, 4, 2, 4, 5};
    } else {
      for (int c = 0; c < f->components(); ++c) {
        fitted[i].push_back(c);
        full[i].push_back(c);
      }
    }
  }
  for (const Field *f : cells) {
    PetscCheck(
        f->center == FieldCenter::Cell && f->values.size() == mesh.tri.size() * f->components(),
        PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
        "recover_fields: '%s' is not a cell field of this rank's triangles", f->name.c_str());
  }
  VertexSums sums;
  PetscCall(sums.setup(mesh));
  const auto &slots = sums.slots();
  const std::size_t ns = slots.size();
  const std::size_t nt = mesh.tri.size();

  // Pass 1: the patches' normals, angles, areas and sample counts.
  constexpr int kGeo = 6;
  std::vector<double> geo(ns * kGeo, 0.0);
  std::vector<Vec3> centroid(nt);
  for (std::size_t t = 0; t < nt; ++t) {
    const auto &v = mesh.tri[t];
    const Vec3 a = point(mesh, v[0]), b = point(mesh, v[1]), c = point(mesh, v[2]);
    centroid[t] = (a + b + c) / 3.0;
    const Vec3 n2 = (b - a).cross(c - a); // twice the area times the normal
    const Vec3 p[3] = {a, b, c};
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = p[(k + 1) % 3] - p[k], e2 = p[(k + 2) % 3] - p[k];
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      double *g = &geo[sums.slot(v[k], sums.region(static_cast<int>(t))) * kGeo];
      for (int d = 0; d < 3; ++d)
        g[d] += 0.5 * n2[d];
      g[3] += angle;
      g[4] += 0.5 * n2.norm();
      g[5] += 1.0;
    }
  }
  PetscCall(sums.reduce(geo, kGeo));
  struct Frame {
    Vec3 origin, t1, t2;
    double s = 1, angle = 0;
    bool interior = false;
  };
  std::vector<Frame> frame(ns);
  for (std::size_t s = 0; s < ns; ++s) {
    const double *g = &geo[s * kGeo];
    Frame &f = frame[s];
    f.origin = point(mesh, slots[s].vertex);
    Vec3 n(g[0], g[1], g[2]);
    if (n.norm() > 0)
      n.normalize();
    else
      n = Vec3(0, 0, 1);
    kernels::tangent_frame(n, f.t1, f.t2);
    f.s = g[5] > 0 ? std::sqrt(g[4] / g[5]) : 1.0;
    if (!(f.s > 0)) f.s = 1.0;
    f.angle = g[3];
    f.interior = std::abs(g[3] - 2 * M_PI) <= kOpenPatch * 2 * M_PI;
  }
  std::vector<double>().swap(geo);

  // One field at a time (its patches' sums are its own: the memory is one field's, not all
  // of them, 1.8 KB a vertex for the four resultants together).
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Field *f = cells[i];
    const int nc = static_cast<int>(fitted[i].size());
    // Pass 2: the least-squares sums of every patch, G (6 values of the symmetric 3 x 3) and R.
    const int wfit = 6 + 3 * nc;
    std::vector<double> fit(ns * wfit, 0.0);
    std::vector<double> sample(nc);
    for (std::size_t t = 0; t < nt; ++t) {
      int at = 0;
      for (int c : fitted[i])
        sample[at++] = f->values[t * f->components() + c];
      for (int k = 0; k < 3; ++k) {
        const int s = sums.slot(mesh.tri[t][k], sums.region(static_cast<int>(t)));
        const Frame &fr = frame[s];
        const Eigen::Vector3d phi =
            kernels::patch_basis(centroid[t], fr.origin, fr.t1, fr.t2, fr.s);
        double *g = &fit[s * wfit];
        g[0] += phi[0] * phi[0];
        g[1] += phi[0] * phi[1];
        g[2] += phi[0] * phi[2];
        g[3] += phi[1] * phi[1];
        g[4] += phi[1] * phi[2];
        g[5] += phi[2] * phi[2];
        for (int c = 0; c < nc; ++c)
          for (int i = 0; i < 3; ++i)
            g[6 + 3 * c + i] += phi[i] * sample[c];
      }
    }
    PetscCall(sums.reduce(fit, wfit));
    // Each slot's fit: coefficients (3 per component), or none.
    std::vector<double> coef(ns * 3 * nc, 0.0);
    std::vector<char> fit_ok(ns, 0);
    std::vector<double> mean(ns * nc, 0.0);
    for (std::size_t s = 0; s < ns; ++s) {
      const double *g = &fit[s * wfit];
      Eigen::Matrix3d G;
      G << g[0], g[1], g[2], g[1], g[3], g[4], g[2], g[4], g[5];
      for (int c = 0; c < nc; ++c)
        mean[s * nc + c] = g[0] > 0 ? g[6 + 3 * c] / g[0] : 0.0;
      if (!kernels::patch_fit_ok(G)) continue;
      fit_ok[s] = 1;
      // The coefficients (a, b1, b2) of each component: G^-1 times its column of R.
      const Eigen::Matrix3d Gi = G.inverse();
      for (int c = 0; c < nc; ++c)
        Eigen::Map<Eigen::Vector3d>{&coef[(s * nc + c) * 3]} =
            Gi * Eigen::Map<const Eigen::Vector3d>(g + 6 + 3 * c);
    }
    std::vector<double>().swap(fit);

    // Pass 3: boundary slots, the interior fits of their patch's vertices evaluated at them.
    const int wb = 1 + nc;
    std::vector<double> bnd(ns * wb, 0.0);
    for (std::size_t t = 0; t < nt; ++t) {
      const int r = sums.region(static_cast<int>(t));
      for (int k = 0; k < 3; ++k) {
        const int sb = sums.slot(mesh.tri[t][k], r);
        if (frame[sb].interior) continue;
        for (int j = 1; j < 3; ++j) {
          const int sw = sums.slot(mesh.tri[(t)][(k + j) % 3], r);
          if (!frame[sw].interior || !fit_ok[sw]) continue;
          const Frame &fw = frame[sw];
          const Eigen::Vector3d phi =
              kernels::patch_basis(frame[sb].origin, fw.origin, fw.t1, fw.t2, fw.s);
          double *b = &bnd[sb * wb];
          b[0] += 1.0;
          for (int c = 0; c < nc; ++c) {
            const double *x = &coef[(sw * nc + c) * 3];
            b[1 + c] += phi[0] * x[0] + phi[1] * x[1] + phi[2] * x[2];
          }
        }
      }
    }
    PetscCall(sums.reduce(bnd, wb));
    std::vector<double> value(ns * nc);
    for (std::size_t s = 0; s < ns; ++s)
      for (int c = 0; c < nc; ++c) {
        double v;
        if (frame[s].interior && fit_ok[s])
          v = coef[(s * nc + c) * 3];
        else if (bnd[s * wb] > 0)
          v = bnd[s * wb + 1 + c] / bnd[s * wb];
        else if (fit_ok[s])
          v = coef[(s * nc + c) * 3];
        else
          v = mean[s * nc + c];
        value[s * nc + c] = v;
      }
    std::vector<double>().swap(coef);
    std::vector<double>().swap(bnd);
    std::vector<double>().swap(mean);

    // The corner field (of the first `with_corners`), and the nodal one on the owned vertices.
    {
      const int m = f->components();
      const std::vector<int> &fi = full[i];
      if (static_cast<int>(i) < with_corners) {
        CornerField cf{f->name, f->type, std::vector<double>(nt * 3 * m)};
        for (std::size_t t = 0; t < nt; ++t)
          for (int k = 0; k < 3; ++k) {
            const int s = sums.slot(mesh.tri[t][k], sums.region(static_cast<int>(t)));
            for (int c = 0; c < m; ++c)
              cf.values[(t * 3 + k) * m + c] = value[s * nc + fi[c]];
          }
        corners.push_back(std::move(cf));
      }
      Field nf{f->name + "_nodal", FieldCenter::Node, f->type,
               std::vector<double>(static_cast<std::size_t>(mesh.num_owned) * m, 0.0), false};
      std::vector<double> weight(mesh.num_owned, 0.0);
      for (std::size_t s = 0; s < ns; ++s) {
        const int v = slots[s].vertex;
        if (v >= mesh.num_owned) continue;
        const double w = std::max(frame[s].angle, 1e-300);
        weight[v] += w;
        for (int c = 0; c < m; ++c)
          nf.values[static_cast<std::size_t>(v) * m + c] += w * value[s * nc + fi[c]];
      }
      for (int v = 0; v < mesh.num_owned; ++v)
        if (weight[v] > 0)
          for (int c = 0; c < m; ++c)
            nf.values[static_cast<std::size_t>(v) * m + c] /= weight[v];
      nodal.push_back(std::move(nf));
    }
  }
  PetscCall(PetscLogEventEnd(event, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

double ErrorEstimate::relative() const {
  const double d = std::sqrt(norm * norm + total * total);
  return d > 0 ? total / d : 0.0;
}

PetscErrorCode
estimate_error(const LocalMesh &mesh, const Field &N, const Field &M, const CornerField &N_rec,
               const CornerField &M_rec,
               const std::function<const Eigen::Matrix<double, 6, 6> &(int)> &compliance,
               ErrorEstimate &out) {
  PetscFunctionBeginUser;
  const std::size_t nt = mesh.tri.size();
  PetscCheck(N.values.size() == 9 * nt && M.values.size() == 9 * nt &&
                 N_rec.values.size() == 27 * nt && M_rec.values.size() == 27 * nt,
             PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "estimate_error: the fields are not tensors of this rank's triangles");
  out.eta.assign(nt, 0.0);
  double sums[2] = {0, 0};
  auto tensor = [](const double *p) {
    kernels::Mat3 a;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        a(i, j) = p[3 * i + j];
    return a;
  };
  for (std::size_t t = 0; t < nt; ++t) {
    kernels::Vec9 X;
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d)
        X[3 * k + d] = mesh.x[mesh.tri[t][k]][d];
    const kernels::MembraneRest r = kernels::membrane_rest(X);
    const Eigen::Matrix<double, 6, 6> &C = compliance(static_cast<int>(t));
    using V6 = Eigen::Matrix<double, 6, 1>;
    const V6 raw =
        kernels::resultant_voigt(tensor(&N.values[9 * t]), tensor(&M.values[9 * t]), r.frame);
    V6 corner[3];
    for (int k = 0; k < 3; ++k)
      corner[k] = kernels::resultant_voigt(tensor(&N_rec.values[27 * t + 9 * k]),
                                           tensor(&M_rec.values[27 * t + 9 * k]), r.frame) -
                  raw;
    // Edge midpoints: exact for the square of the linear difference.
    double e2 = 0;
    for (int k = 0; k < 3; ++k)
      e2 += kernels::resultant_energy_density(0.5 * (corner[k] + corner[(k + 1) % 3]), C);
    e2 *= r.area / 3.0;
    out.eta[t] = std::sqrt(std::max(e2, 0.0));
    sums[0] += std::max(e2, 0.0);
    sums[1] += r.area * kernels::resultant_energy_density(raw, C);
  }
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, sums, 2, MPI_DOUBLE, MPI_SUM, mesh.comm));
  out.total = std::sqrt(sums[0]);
  out.norm = std::sqrt(std::max(sums[1], 0.0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

} // namespace thinshell
