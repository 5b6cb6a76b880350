# A small curved shell with every energy term, support and load on: for -snes_test_jacobian.
mesh: {file: ../../../meshes/cylinder_patch.geo}
material: {E: 1.0e4, nu: 0.3, thickness: 0.05}
model: {bending: hinge, membrane: stvk}
bc:
  clamped: arc0
  symmetry_x: side0
  displace: arc1
  displace_arc1: 0.01,0.02,-0.03
load:
  pressure: 5
  traction: 0.1,0.2,-1
  force: crown
  force_crown: 0,0,-1
  moment: side1
  moment_side1: 0.3
  steps: 2
probe: crown
probe_crown: 0,0.5,1
