# Buckling of a simply supported square plate in uniaxial compression (Timoshenko & Gere;
# docs/benchmarks.md section 4): unit square, E = 1e4, nu = 0.3, t = 0.01 (D = E t^3 / (12 (1 -
# nu^2)) = 9.158e-4); out-of-plane displacement held on every edge, rotations free; in plane,
# u_x held on the left edge and u_y at the center (rigid motions only), so that a total force
# P = 1 along -x on the right edge makes a uniform N_x = -1 per unit length. The first buckling
# load factor is N_cr = 4 pi^2 D / b^2 = 0.036154 (k = 4, one half-wave each way).
mesh: {file: ../meshes/square.geo, size: 0.03125}
material: {E: 1.0e4, nu: 0.3, thickness: 0.01}
model: {bending: morley}
analysis: buckling
buckling: {modes: 4}
bc:
  fix_z: boundary
  fix_x: left
  fix_y: center
load:
  force: right
  force_right: [-1, 0, 0]
probe: center
probe_center: [0.5, 0.5, 0]
