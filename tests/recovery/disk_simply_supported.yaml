# The simply supported disk of radius a = 1 under a uniform pressure (examples/disk_clamped.yaml
# pinned instead of clamped): w_center = (5 + nu) / (1 + nu) q a^4 / (64 D) = 6.37019e-5, and the
# closed-form moments M_r = q/16 (3 + nu)(a^2 - r^2), M_t = q/16 ((3 + nu) a^2 - (1 + 3 nu) r^2)
# that tools/effectivity.py --exact ss_disk compares with.
mesh:
  file: ../../meshes/disk.geo
  size: 0.03125
material:
  E: 1.092e6
  nu: 0.3
  thickness: 0.01
bc:
  pinned: boundary
load:
  pressure: 1.0e-4
probe: center
probe_center: 0,0,0
reference:
  probe: center
  component: z
  value: 6.37019e-5
  source: "Timoshenko, simply supported circular plate, (5 + nu)/(1 + nu) q a^4/(64 D)"
