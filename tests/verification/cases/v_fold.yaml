# Stability with nearly folded hinges: a "V" of two unit flaps folded by 179 deg (opening 1 deg,
# meshes/v_fold.geo), both far edges clamped, the flaps pushed apart by equal and opposite
# dead loads normal to the mid-plane (total 1e-5 each; w/t ~ 1e-3, linear regime).
# The problem is mirror-symmetric in z = 0: the probes at the flaps' mid-points must move in
# opposite z directions by the same amount, and the fold line must not move in z.
mesh: {file: ../../../meshes/v_fold.geo}
material: {E: 1.092e6, nu: 0.3, thickness: 0.01}
model: {bending: hinge}   # nearly folded hinges: the hinge angle near 179 deg
bc: {clamped: [endA, endB]}
load:
  force: [flapA, flapB]
  force_flapA: 0,0,1.0e-5
  force_flapB: 0,0,-1.0e-5
probe: [a, b, foldmid]
probe_a: 0.49998096,0.5,0.00436330
probe_b: 0.49998096,0.5,-0.00436330
probe_foldmid: 0,0.5,0
