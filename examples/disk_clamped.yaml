# Clamped circular plate of radius a = 1 under a uniform pressure, small deflection.
# Reference (Timoshenko & Woinowsky-Krieger, docs/benchmarks.md section 1):
#   w_center = q a^4 / (64 D),  D = E t^3 / (12 (1 - nu^2)).
# With E = 1.092e6, t = 0.01, nu = 0.3: D = 0.1; q = 1e-4: w_center = 1.5625e-5
# (w/t = 1.6e-3: linear regime). The boundary is a polygon inscribed in the circle.
# morley: +2.7e-03 at h = 1/32 (+6.8e-04 at 1/64).
mesh:
  file: ../meshes/disk.geo
  size: 0.03125             # 1/32
material:
  E: 1.092e6
  nu: 0.3
  thickness: 0.01
model:
  bending: morley           # the default: right on any mesh, with the material's nu
  membrane: stvk
bc:
  clamped: boundary
load:
  pressure: 1.0e-4
probe: center
probe_center: 0,0,0
reference:
  probe: center
  component: z
  value: 1.5625e-5
  source: "Timoshenko, clamped circular plate, q a^4/(64 D)"
