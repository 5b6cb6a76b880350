# Euler buckling of a strip (docs/benchmarks.md section 4): L = 10, b = 1, t = 0.1, E = 1.2e6,
# nu = 0 (EI = E t^3 b / 12 = 100), pinned at both ends (displacements held at x = 0; at x = L
# free along the strip, where the compressive force P = 1 acts), so the first buckling load
# factor is P_cr = pi^2 E t^3 b / (12 L^2) = 9.8696.
mesh: {file: ../meshes/euler_strip.geo, size: 0.125}
material: {E: 1.2e6, nu: 0.0, thickness: 0.1}
model: {bending: morley}
analysis: buckling
buckling: {modes: 4}
bc:
  pinned: left
  fix_y: right
  fix_z: right
load:
  force: right
  force_right: [-1, 0, 0]
probe: mid
probe_mid: [5, 0.5, 0]
