# A bimetal cantilever strip (invar below, brass above, nu = 0) heated uniformly by dT = 0.5: its
# curvature by lamination theory equals Timoshenko's bimetal formula, and its tip rises by
# k L^2 / 2 (tests/sections).
mesh: {file: ../../../meshes/strip.geo, size: 0.125}
material:
  E: 1
  nu: 0
  thickness: 0.1
  invar: {E: 1.4e5, nu: 0, alpha: 1.2e-6}
  brass: {E: 1.0e5, nu: 0, alpha: 1.9e-5}
section:
  strip: {plies: [invar, brass], ply_thickness: [0.04, 0.06]}
model: {linear: true}
bc: {clamped: clamp}
load: {temperature: 0.5}
probe: tip
probe_tip: [12, 0.5, 0]
