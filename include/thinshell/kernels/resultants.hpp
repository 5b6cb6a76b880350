// Stress resultants of one triangle, the quantities engineers read: the membrane force N and the
// bending moment M (symmetric 3 x 3 tensors in the global frame, tangent to the surface), the
// stresses at the two faces and their von Mises values. From the triangle's rest data, its
// displacement and the change of its discrete second fundamental form (midedge.hpp).
//
// Pure functions: no PETSc, no MPI, no mesh.
//
// Conventions (docs/theory/resultants.md; for the output fields docs/guide/resultants.md):
//   - n is the triangle's unit normal, (X1 - X0) x (X2 - X0) normalized (the mesh orientation);
//     zeta is the coordinate through the thickness along n, "top" the face zeta = +t/2 and
//     "bottom" the face zeta = -t/2.
//   - N = integral of the stress over the thickness, force per unit length; M = integral of
//     zeta times the stress, moment per unit length. So the stress is
//         sigma(zeta) = N / t + 12 M zeta / t^3,   sigma_top = N/t + 6 M/t^2,
//                                                  sigma_bottom = N/t - 6 M/t^2,
//     and M > 0 stretches the top face. For a plate with n = +z and deflection w along n,
//     M = -D ((1 - nu) w_,ab + nu w_,cc delta_ab), i.e. M_xx = -D (w_xx + nu w_yy): Timoshenko's
//     sign (sagging positive) when the load pushes along +n (a pressure p > 0), so the center of
//     a simply supported square plate has M_xx = M_yy = +0.0479 q a^2.
//   - Material: plane stress, lambda = E nu / (1 - nu^2), mu = E / (2 (1 + nu)).
//
// Mathematics. T = [t1 t2] the rest frame of membrane_rest (orthonormal, t1 along X1 - X0),
// Dm its rest edge matrix, Hu the displacement gradient (membrane.hpp).
//   Membrane: G the strain of the membrane formulation (Green-Lagrange, or small strain), and
//     S = lambda tr(G) I + 2 mu G (second Piola-Kirchhoff, rest frame). t S is the force per unit
//     rest length in the rest frame; it is pushed to the deformed surface as the Cauchy membrane
//     force, per unit deformed length:
//         N = F (t S) F^T / J,   F = T + Hu (3 x 2),   J = sqrt(det(F^T F)) (area ratio),
//     exact for uniform tension at any stretch.
//   Bending: db = b - b_rest, the change of the second fundamental form in the edge basis
//     (e1 = X1 - X0, e2 = X2 - X0; midedge.hpp, b < 0 where the surface curves toward n). In the
//     rest frame the curvature change is
//         K = Dm^-T db Dm^-1   (K = -grad grad w for a plate),
//     whose energy density is midedge.hpp's (t^3 / 12) [(lambda / 2) tr(K)^2 + mu tr(K^2)]; its
//     conjugate m = (t^3 / 12) (lambda tr(K) I + 2 mu K) = D [(1 - nu) K + nu tr(K) I] is pushed
//     forward as N is: M = F m F^T / J.
//     With b = sum_i II_i B_i (midedge.hpp), Dm^-T B_i Dm^-1 = n_i n_i^T / h_i^2 (n_i the in-plane
//     unit normal of edge i, h_i the altitude onto it, |e_i| h_i = 2 A), so
//         K = sum_i dII_i n_i n_i^T / h_i^2 ~= (1 / A) sum_i (dtheta_i / 2) |e_i| n_i n_i^T
//     for the averaged mid-edge normals (dII_i = 2 h_i (sin(theta_i/2) - sin(theta_rest_i/2))):
//     the triangle curvature gathered from its three hinge angles. The hinge model's moments use
//     this K.
//   Kinematics: Finite (Green-Lagrange strain, pushed forward as above); SmallStrain (the
//     small-strain membrane of -model_membrane linear, whose force is t S per rest length: t S and
//     m are turned onto the deformed surface by the rotation R of F = R U, its polar
//     decomposition, N = R (t S) R^T, M = R m R^T); Linear (small-deflection theory,
//     -model_linear: small strain, db linearized by the caller, R = T: tensors in the rest plane).
//   von Mises of a plane stress state s (3 x 3, tangent): sqrt(3/2 s:s - 1/2 tr(s)^2), which is
//   sqrt(s11^2 + s22^2 - s11 s22 + 3 s12^2) in any tangent frame.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <Eigen/LU>

#include "thinshell/kernels/common.hpp"
#include "thinshell/kernels/membrane.hpp"

namespace thinshell::kernels {

enum class Kinematics { Finite, SmallStrain, Linear };

struct Resultants {
  Mat3 N = Mat3::Zero();      ///< membrane force (force per unit length)
  Mat3 M = Mat3::Zero();      ///< bending moment (moment per unit length)
  Mat3 top = Mat3::Zero();    ///< stress at zeta = +t/2 (the face n points to)
  Mat3 bottom = Mat3::Zero(); ///< stress at zeta = -t/2
  double von_mises_top = 0, von_mises_bottom = 0;
};

// lambda tr(A) I + 2 mu A, the plane-stress law applied to a strain-like 2 x 2 tensor.
inline Eigen::Matrix2d plane_stress(const Eigen::Matrix2d &A, double E, double nu) {
  double lambda, mu;
  plane_stress_lame(E, nu, &lambda, &mu);
  return lambda * A.trace() * Eigen::Matrix2d::Identity() + 2.0 * mu * A;
}

// K = Dm^-T db Dm^-1: the curvature change in the rest frame of r from the change db of the
// second fundamental form in the edge basis (r from membrane_rest of the same rest triangle).
inline Eigen::Matrix2d curvature_change(const MembraneRest &r, const Eigen::Matrix2d &db) {
  return r.Dm_inv.transpose() * db * r.Dm_inv;
}

// von Mises equivalent stress of a plane stress state given as a 3 x 3 tensor (any frame).
inline double von_mises(const Mat3 &s) {
  const double tr = s.trace();
  return std::sqrt(std::max(0.0, 1.5 * s.cwiseProduct(s).sum() - 0.5 * tr * tr));
}

// The push-forward of the rest plane to the deformed one for a triangle of rest data r and
// displacement gradient Hu: F / sqrt(J) (Finite), the rotation R of the polar decomposition of
// F = frame + Hu (SmallStrain), or the rest frame itself (Linear).
inline Eigen::Matrix<double, 3, 2>
push_forward(const MembraneRest &r, const Eigen::Matrix<double, 3, 2> &Hu, Kinematics kin) {
  if (kin == Kinematics::Linear) return r.frame;
  const Eigen::Matrix<double, 3, 2> F = r.frame + Hu;
  const Eigen::Matrix2d C = F.transpose() * F;
  const double J = std::sqrt(C.determinant());
  if (kin == Kinematics::Finite) return F / std::sqrt(J);
  // U = sqrt(C) = (C + J I) / sqrt(tr C + 2 J) for a 2 x 2 SPD C; R = F U^-1.
  const Eigen::Matrix2d U = (C + J * Eigen::Matrix2d::Identity()) / std::sqrt(C.trace() + 2.0 * J);
  return F * U.inverse();
}

// The resultants of one triangle. r: membrane_rest of its rest positions; u: the displacements
// [u0; u1; u2] from them; db: b - b_rest of its bending model (edge basis; zero without bending);
// with_membrane: false when the case has no membrane energy (then N = 0). E, nu, t: material.
inline Resultants triangle_resultants(const MembraneRest &r, const Vec9 &u,
                                      const Eigen::Matrix2d &db, double E, double nu, double t,
                                      Kinematics kin, bool with_membrane) {
  Eigen::Matrix<double, 3, 2> Hu;
  const Eigen::Matrix2d G = kin == Kinematics::Finite ? membrane_strain<false>(r, u, &Hu)
                                                      : membrane_strain<true>(r, u, &Hu);
  const Eigen::Matrix<double, 3, 2> P = push_forward(r, Hu, kin);
  // Exactly symmetric (the products are symmetric only to round-off), and so are the faces'.
  auto sym = [](const Mat3 &A) -> Mat3 { return 0.5 * (A + A.transpose()); };
  Resultants out;
  if (with_membrane) out.N = sym(t * P * plane_stress(G, E, nu) * P.transpose());
  const Eigen::Matrix2d m = (t * t * t / 12.0) * plane_stress(curvature_change(r, db), E, nu);
  out.M = sym(P * m * P.transpose());
  out.top = out.N / t + (6.0 / (t * t)) * out.M;
  out.bottom = out.N / t - (6.0 / (t * t)) * out.M;
  out.von_mises_top = von_mises(out.top);
  out.von_mises_bottom = von_mises(out.bottom);
  return out;
}

// The resultants of a triangle of a general section (laminate.hpp): A, B, D and the thermal
// resultants N_T, M_T (already times the temperature and load factor) in the rest frame of r;
// e0 the membrane strain, k the curvature change (strain-like Voigt),
//   N = A e0 + B k - N_T,  M = B e0 + D k - M_T,
// pushed forward as triangle_resultants does. The face stresses are those of a homogeneous layer
// of thickness t, N/t +- 6 M/t^2 (exact for one isotropic or orthotropic layer under a linear
// temperature); for a laminate the plies' own stresses are the caller's (ply_stress). Also
// returns e0 and k as 3 x 3 tensors in the rest plane (strain and curvature change fields).
struct SectionResultants : Resultants {
  Mat3 strain = Mat3::Zero();               ///< membrane strain (rest plane, global coordinates)
  Mat3 curvature = Mat3::Zero();            ///< curvature change K (rest plane, global coordinates)
  Vec3 e0 = Vec3::Zero(), k = Vec3::Zero(); ///< the same, strain-like Voigt in the rest frame
};

inline SectionResultants triangle_resultants_section(const MembraneRest &r, const Vec9 &u,
                                                     const Eigen::Matrix2d &db, const Mat3 &A,
                                                     const Mat3 &B, const Mat3 &D, const Vec3 &NT,
                                                     const Vec3 &MT, double t, Kinematics kin,
                                                     bool with_membrane) {
  Eigen::Matrix<double, 3, 2> Hu;
  const Eigen::Matrix2d G = kin == Kinematics::Finite ? membrane_strain<false>(r, u, &Hu)
                                                      : membrane_strain<true>(r, u, &Hu);
  const Eigen::Matrix<double, 3, 2> P = push_forward(r, Hu, kin);
  auto sym = [](const Mat3 &X) -> Mat3 { return 0.5 * (X + X.transpose()); };
  auto tensor = [](const Vec3 &s) {
    Eigen::Matrix2d T;
    T << s[0], s[2], s[2], s[1];
    return T;
  };
  const Eigen::Matrix2d K = curvature_change(r, db);
  SectionResultants out;
  out.e0 = with_membrane ? Vec3(G(0, 0), G(1, 1), 2.0 * G(0, 1)) : Vec3::Zero();
  out.k = Vec3(K(0, 0), K(1, 1), 2.0 * K(0, 1));
  if (with_membrane) out.N = sym(P * tensor(A * out.e0 + B * out.k - NT) * P.transpose());
  out.M = sym(P * tensor(B * out.e0 + D * out.k - MT) * P.transpose());
  out.top = out.N / t + (6.0 / (t * t)) * out.M;
  out.bottom = out.N / t - (6.0 / (t * t)) * out.M;
  out.von_mises_top = von_mises(out.top);
  out.von_mises_bottom = von_mises(out.bottom);
  Eigen::Matrix2d e;
  e << out.e0[0], 0.5 * out.e0[2], 0.5 * out.e0[2], out.e0[1];
  out.strain = sym(r.frame * e * r.frame.transpose());
  out.curvature = sym(r.frame * K * r.frame.transpose());
  return out;
}

} // namespace thinshell::kernels
