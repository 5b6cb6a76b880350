# The T of three strips (t_joint.geo) held at the stem's far edge, a force on the right strip's
# far edge: the stem carries the moment P L and turns the joint by P L^2 / (E I); the joint turns
# as one, so the right tip falls by that turn times L plus its own bending, (4/3) P L^3 / (E I),
# and the left strip, unloaded, turns rigidly with the joint: its tip rises by P L^3 / (E I)
# (nu = 0, all strips of length L; the stem's stretching is 1e-4 of that).
mesh: {file: t_joint.geo}
material: {E: 1.2e6, nu: 0, thickness: 0.02}
model: {linear: true}
bc: {clamped: stem_tip}
load: {force: right_tip, force_right_tip: [0, 0, -1e-4]}
probe: tip,left,stem
probe_tip: [1, 0.125, 0]
probe_left: [-1, 0.125, 0]
probe_stem: [0, 0.125, -1]
