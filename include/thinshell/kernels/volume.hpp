// The signed volume of the cone from an origin o over one triangle, the potential of a pressure
// on a surface whose boundary does not move. Pure function: no PETSc, no MPI, no mesh.
#pragma once

#include <Eigen/Geometry>

#include "thinshell/kernels/common.hpp"

namespace thinshell::kernels {

// x = [x0; x1; x2] relative to the origin (current positions, counter-clockwise).
//   V = x0 . (x1 x x2) / 6
//   dV/dx0 = (x1 x x2)/6,  dV/dx1 = (x2 x x0)/6,  dV/dx2 = (x0 x x1)/6
//   d2V/dx0 dx1 = -[x2]_x / 6,  d2V/dx1 dx2 = -[x0]_x / 6,  d2V/dx2 dx0 = -[x1]_x / 6,
//   diagonal blocks zero, d2V/dxj dxi = (d2V/dxi dxj)^T   ([a]_x b = a x b).
// Summed over a surface, grad V at a vertex equals the follower pressure load N/6 of each of its
// triangles wherever the vertex's triangles close around it: p V is the potential of a pressure
// on a surface whose boundary is held (or lies on symmetry planes through the origin).
inline double cone_volume(const Vec9 &x, Vec9 *grad, Mat9 *hess) {
  const Vec3 x0 = x.segment<3>(0), x1 = x.segment<3>(3), x2 = x.segment<3>(6);
  const Vec3 c12 = x1.cross(x2);
  const double V = x0.dot(c12) / 6.0;
  if (grad) {
    grad->segment<3>(0) = c12 / 6.0;
    grad->segment<3>(3) = x2.cross(x0) / 6.0;
    grad->segment<3>(6) = x0.cross(x1) / 6.0;
  }
  if (hess) {
    auto skew = [](const Vec3 &a) {
      Mat3 s;
      s << 0, -a[2], a[1], a[2], 0, -a[0], -a[1], a[0], 0;
      return s;
    };
    Mat9 &H = *hess;
    H.setZero();
    const Mat3 h01 = -skew(x2) / 6.0, h12 = -skew(x0) / 6.0, h20 = -skew(x1) / 6.0;
    H.block<3, 3>(0, 3) = h01;
    H.block<3, 3>(3, 0) = h01.transpose();
    H.block<3, 3>(3, 6) = h12;
    H.block<3, 3>(6, 3) = h12.transpose();
    H.block<3, 3>(6, 0) = h20;
    H.block<3, 3>(0, 6) = h20.transpose();
  }
  return V;
}

} // namespace thinshell::kernels
