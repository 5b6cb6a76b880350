# A bimetal cantilever strip heated by dT = 250 on the nonlinear path, its plies expanding along
# the strip only (alpha2 = 0: no curl across the width, which an isotropic strip this wide also
# has): a circular arc turning its tip by 0.79 rad, of the strain and curvature of lamination
# theory (tests/sections; examples/bimetal_strip.yaml is the isotropic strip).
mesh: {file: ../../../meshes/strip.geo, size: 0.125}
material:
  E: 1
  nu: 0
  thickness: 0.1
  invar: {E1: 1.4e5, E2: 1.4e5, G12: 7e4, nu12: 0, alpha1: 1.2e-6, alpha2: 0}
  brass: {E1: 1.0e5, E2: 1.0e5, G12: 5e4, nu12: 0, alpha1: 1.9e-5, alpha2: 0}
section:
  strip: {plies: [invar, brass], ply_thickness: [0.04, 0.06], orientation: [1, 0, 0]}
bc: {clamped: clamp}
load: {temperature: 250, steps: 5}
probe: tip
probe_tip: [12, 0.5, 0]
