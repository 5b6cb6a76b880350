# A heated bimetal strip: a cantilever 12 long, 1 wide, of invar (0.04 thick, alpha = 1.2e-6)
# below brass (0.06 thick, alpha = 1.9e-5), heated uniformly by 250 degrees: it curls into a
# circular arc of the curvature of Timoshenko's bimetal formula (nu = 0 here, as in his beam
# theory), its tip turning by 0.79 rad on the nonlinear path (tests/sections checks the arc).
mesh: {file: ../meshes/strip.geo, size: 0.125}
material:
  E: 1
  nu: 0
  thickness: 0.1
  invar: {E: 1.4e5, nu: 0, alpha: 1.2e-6}
  brass: {E: 1.0e5, nu: 0, alpha: 1.9e-5}
section:
  strip: {plies: [invar, brass], ply_thickness: [0.04, 0.06]}
bc: {clamped: clamp}
load: {temperature: 250, steps: 5}
probe: tip
probe_tip: [12, 0.5, 0]
