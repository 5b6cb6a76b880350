// Follower pressure load on one triangle. Pure function: no PETSc, no MPI, no mesh.
#pragma once

#include "thinshell/kernels/common.hpp"

namespace thinshell::kernels {

// x = current positions [x0; x1; x2]. A pressure p acts along N = (x1-x0) x (x2-x0) (the normal
// of the counter-clockwise orientation, |N| = 2 area): the total force p area n is lumped equally
// onto the vertices,
//   f_i = p N / 6,   i = 0, 1, 2,
// and it follows the deformation. With [a]_x b = a x b,
//   dN/dx0 = [x2 - x1]_x,   dN/dx1 = -[x2 - x0]_x = [x0 - x2]_x,   dN/dx2 = [x1 - x0]_x,
//   dfdx (9 x 9) has the block (i, j) = (p/6) dN/dx_j for every i.
// This is the Jacobian df/dx of the force (not symmetric; the load is conservative only on
// closed or suitably supported surfaces). f (9) and dfdx may be null. A zero-area triangle
// gives zero force.
inline void pressure_force(const Vec9 &x, double p, Vec9 *f, Mat9 *dfdx) {
  const Vec3 x0 = x.segment<3>(0), x1 = x.segment<3>(3), x2 = x.segment<3>(6);
  const double c = p / 6.0;
  if (f) {
    const Vec3 fi = c * (x1 - x0).cross(x2 - x0);
    for (int i = 0; i < 3; ++i)
      f->segment<3>(3 * i) = fi;
  }
  if (dfdx) {
    auto skew = [c](const Vec3 &a) {
      Mat3 S;
      S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
      return Mat3(c * S);
    };
    const Mat3 K0 = skew(x2 - x1), K1 = skew(x0 - x2), K2 = skew(x1 - x0);
    for (int i = 0; i < 3; ++i) {
      dfdx->block<3, 3>(3 * i, 0) = K0;
      dfdx->block<3, 3>(3 * i, 3) = K1;
      dfdx->block<3, 3>(3 * i, 6) = K2;
    }
  }
}

} // namespace thinshell::kernels
