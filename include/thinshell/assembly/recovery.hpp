// Recovered (nodal) resultants and the error estimate from them (docs/theory/recovery.md).
//
// The patch recovery of Zienkiewicz and Zhu (kernels/recovery.hpp) over the whole distributed
// mesh: a vertex's patch is every triangle of one surface group around it, on any rank; its
// sums are added up at the vertex's owner and returned to the ranks that share the vertex, so
// the recovered values do not depend on the partition (up to the order of a sum). Boundary
// vertices (those whose patch does not close around them: mesh edges, symmetry planes, the
// edges of a surface group) take the mean of the fits of their patch's interior vertices
// evaluated at them, the boundary treatment of Zienkiewicz and Zhu; a patch without interior
// vertices uses its own fit, or its mean where it has fewer than three samples.
#pragma once

#include "thinshell/io/field.hpp"
#include "thinshell/mesh/local_mesh.hpp"

#include <Eigen/Core>
#include <functional>
#include <petscsys.h>
#include <vector>

namespace thinshell {

/// The recovered fields of the cell fields `cells` (symmetric tensors, vectors or scalars): the
/// corner values of the first `with_corners` (CornerField, named like the cell field) and every
/// one's nodal field "<name>_nodal" on the owned vertices (where several surface groups meet at
/// a vertex, the mean of their values weighted by their angles at it). Collective.
PetscErrorCode recover_fields(const LocalMesh &mesh, const std::vector<const Field *> &cells,
                              int with_corners, std::vector<CornerField> &corners,
                              std::vector<Field> &nodal);

/// The error estimate of the resultants: per local triangle the energy norm of the recovered
/// (corner) minus the raw (cell) membrane force and moment, eta_T^2 = int_T e . C e dA with C
/// the section's compliance in the triangle's rest frame (`compliance(t)`, 6 x 6, see
/// kernels::resultant_energy_density), exact for the linear-minus-constant difference; the
/// totals over all ranks: eta^2 = sum eta_T^2 and the raw resultants' norm^2. Collective.
struct ErrorEstimate {
  std::vector<double> eta; ///< per local triangle: eta_T
  double total = 0;        ///< sqrt(sum eta_T^2)
  double norm = 0;         ///< the raw resultants' energy norm
  /// eta / sqrt(norm^2 + eta^2): the relative error of the resultants in the energy norm.
  double relative() const;
};
PetscErrorCode
estimate_error(const LocalMesh &mesh, const Field &N, const Field &M, const CornerField &N_rec,
               const CornerField &M_rec,
               const std::function<const Eigen::Matrix<double, 6, 6> &(int)> &compliance,
               ErrorEstimate &out);

} // namespace thinshell
