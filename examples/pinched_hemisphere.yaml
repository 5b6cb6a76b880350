# Pinched hemisphere with an 18 degree hole (MacNeal & Harder 1985; docs/benchmarks.md section 2),
# quarter model with two symmetry planes: radial point loads of alternating sign on the free
# equator, 2 on the full shell, 1 on the quarter (outward at (R,0,0), inward at (0,R,0)); u_z
# held at one load point to remove the rigid translation (its reaction is zero). Reference:
# radial displacement under a load, about 0.0936 (Kirchhoff-Love, holed shell). morley: -1.3e-03
# at h = 0.25 (the hinge model -4.6e-01). The linear answer to a load that deflects the shell by
# 2.4 t: thinshell warns linear_large_deflection (the nonlinear path gives 0.6 % less).
mesh: {file: ../meshes/hemisphere_quarter.geo, size: 0.25}
material: {E: 6.825e7, nu: 0.3, thickness: 0.04}
model: {bending: morley, linear: true}
bc:
  symmetry_x: sym_x
  symmetry_y: sym_y
  fix_z: load_x
load:
  force: load_x,load_y
  force_load_x: [1, 0, 0]
  force_load_y: [0, -1, 0]
probe: load_x,load_y
probe_load_x: [10, 0, 0]
probe_load_y: [0, 10, 0]
reference: {probe: load_x, component: x, value: 0.0936,
            source: "pinched hemisphere, Kirchhoff-Love on the holed shell"}
