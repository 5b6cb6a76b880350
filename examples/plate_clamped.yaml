# Clamped unit square plate under a uniform pressure, small deflection.
# Reference (Timoshenko & Woinowsky-Krieger, docs/benchmarks.md section 1):
#   w_center = 0.00126532 q a^4 / D,  D = E t^3 / (12 (1 - nu^2)).
# With E = 1.092e6, t = 0.01, nu = 0.3: D = 0.1; q = 1e-4, a = 1: w_center = 1.26532e-6
# (w/t = 4e-4: deep in the linear regime). morley prints a relative error of +3.5e-03 (it
# converges at second order: +8.8e-04 at h = 1/128); no model warning (the clean case).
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
  pressure: 1.0e-4
probe: center
probe_center: 0.5,0.5,0
reference:
  probe: center
  component: z
  value: 1.26532e-6
  source: "Timoshenko, clamped square, 0.00126532 q a^4/D"
