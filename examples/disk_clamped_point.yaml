# Clamped circular plate of radius a = 1 under a center point load, small deflection.
# Reference (Timoshenko & Woinowsky-Krieger, docs/benchmarks.md section 1):
#   w_center = P a^2 / (16 pi D),  D = E t^3 / (12 (1 - nu^2)).
# With E = 1.092e6, t = 0.01, nu = 0.3: D = 0.1; P = 1e-5: w_center = 1.98943679e-6
# (w/t = 2e-4: linear regime). The load acts on the embedded center point of disk.geo.
# morley: +8.1e-03 at h = 1/32 (+2.3e-03 at 1/64).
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
  force: center
  force_center: 0,0,1.0e-5
probe: center
probe_center: 0,0,0
reference:
  probe: center
  component: z
  value: 1.98943679e-6
  source: "Timoshenko, clamped circular plate, center load, P a^2/(16 pi D)"
