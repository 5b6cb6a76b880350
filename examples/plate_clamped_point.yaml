# Clamped unit square plate under a center point load, small deflection.
# Reference (the series of tests/solver/plate_series.py, docs/benchmarks.md section 1;
# Timoshenko & Woinowsky-Krieger tabulate 0.0056):
#   w_center = 0.00561202 P a^2 / D,  D = E t^3 / (12 (1 - nu^2)).
# With E = 1.092e6, t = 0.01, nu = 0.3: D = 0.1; P = 1e-5, a = 1: w_center = 5.61202e-7
# (w/t = 5.6e-5: linear regime). The load acts on the embedded center point of square.geo.
# Kirchhoff theory gives a finite center deflection under a point load (the moment, not w, is
# log-singular); the discrete model converges to it more slowly than under a uniform load.
# morley: +7.7e-03 at h = 1/64 (+2.2e-03 at 1/128; the hinge model +3.4e-03 and +1.3e-03).
mesh:
  file: ../meshes/square.geo
  size: 0.015625            # 1/64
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
  force: center
  force_center: 0,0,1.0e-5
probe: center
probe_center: 0.5,0.5,0
reference:
  probe: center
  component: z
  value: 5.61202e-7
  source: "clamped square, center load, 0.00561202 P a^2/D (series, tests/solver/plate_series.py; Timoshenko 0.0056)"
