# Three strips meeting at a junction edge (a T seen along it, tests/sections/cases/t_joint.geo),
# the junction clamped, a force on the right strip's far edge: the right strip is a cantilever
# (nu = 0: beam theory, P L^3 / (3 E I)), and the clamp holds every sheet's director at the joint,
# so the other two strips do not move.
mesh: {file: t_joint.geo}
material: {E: 1.2e6, nu: 0, thickness: 0.02}
model: {linear: true}
bc: {clamped: joint}
load: {force: right_tip, force_right_tip: [0, 0, -1e-4]}
probe: tip,left,stem
probe_tip: [1, 0.125, 0]
probe_left: [-1, 0.125, 0]
probe_stem: [0, 0.125, -1]
