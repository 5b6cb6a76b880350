# bad input: a shell too thin for double precision on this mesh: the pinched hemisphere
# (examples/pinched_hemisphere.yaml) at t/R = 1e-5, linear. The factorization's solution leaves a
# residual |F0 + J du| of about 2e-4 |F0| (iterative refinement does not lower it: round-off),
# above the stopping test (sqrt(1e-9) = 3.2e-5): no answer, one clear error, no cutbacks.
mesh: {file: ../../../meshes/hemisphere_quarter.geo, size: 0.35}
material: {E: 6.825e7, nu: 0.3, thickness: 1.0e-4}
model: {bending: hinge, linear: true}
bc:
  symmetry_x: sym_x
  symmetry_y: sym_y
  fix_z: load_x
load:
  force: load_x,load_y
  force_load_x: [1, 0, 0]
  force_load_y: [0, -1, 0]
