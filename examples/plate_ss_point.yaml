# Simply supported unit square plate under a center point load, small deflection.
# Reference (Timoshenko & Woinowsky-Krieger, docs/benchmarks.md section 1):
#   w_center = 0.0116011 P a^2 / D,  D = E t^3 / (12 (1 - nu^2)).
# With E = 1.092e6, t = 0.01, nu = 0.3: D = 0.1; P = 1e-5, a = 1: w_center = 1.16011e-6
# (w/t = 1.2e-4: linear regime). The load acts on the embedded center point of square.geo.
# Kirchhoff theory gives a finite center deflection under a point load (the moment, not w, is
# log-singular); the discrete model converges to it more slowly than under a uniform load.
# morley: +3.5e-03 at h = 1/64 (+1.0e-03 at 1/128).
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
  pinned: boundary
load:
  force: center
  force_center: 0,0,1.0e-5
probe: center
probe_center: 0.5,0.5,0
reference:
  probe: center
  component: z
  value: 1.16011e-6
  source: "Timoshenko, simply supported square, center load, 0.0116011 P a^2/D"
