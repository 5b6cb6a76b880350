# Pinched cylinder with rigid diaphragms (Belytschko et al. 1985; docs/benchmarks.md section 2),
# octant model with three symmetry planes: two opposite radial point loads P = 1 at mid-length
# (P/4 on the octant); ends on rigid diaphragms (u_x = u_z = 0). Reference: radial displacement
# under the load, 1.8248e-5 (inward). morley: +1.9e-02 (too flexible) at h = 5, +7.4e-03 at
# 2.5, at 5 times the cost (the point load's own scale wants a finer mesh under it).
mesh: {file: ../meshes/pinched_cylinder_octant.geo, size: 5}
material: {E: 3.0e6, nu: 0.3, thickness: 3}
model: {bending: morley, linear: true}
bc:
  fix_x: diaphragm
  fix_z: diaphragm
  symmetry_y: mid
  symmetry_x: top
  symmetry_z: side
load:
  force: load
  force_load: [0, 0, -0.25]
probe: load
probe_load: [0, 0, 300]
reference: {probe: load, component: z, value: -1.8248e-5,
            source: "pinched cylinder, Belytschko et al. 1985"}
