// Shared fixed-size types of the element kernels (the kernel layer, docs/guide/architecture.md
// and docs/theory/README.md: no PETSc, no MPI, no mesh).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry> // cross products

namespace thinshell::kernels {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec9 = Eigen::Matrix<double, 9, 1>;
using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;

} // namespace thinshell::kernels
