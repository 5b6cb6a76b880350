# An I-beam cantilever (span / depth 20), flanges and web meshed as surfaces meeting at junction
# edges, a tip load on the web; against beam theory with the web's shear, and the top flange's
# stress near the root against M c / I (tests/sections has the checks).
mesh: {file: ../meshes/i_beam.geo, size: 0.05}
material: {E: 2e7, nu: 0.3, thickness: 0.02, steel: {E: 2e7, nu: 0.3}}
section:
  flange_top: {thickness: 0.03, material: steel}
  flange_bottom: {thickness: 0.03, material: steel}
  web: {thickness: 0.02, material: steel}
model: {linear: true}
bc: {clamped: root}
load: {force: tip_web, force_tip_web: [0, 0, -0.1]}
probe: tip,flange
probe_tip: [10, 0, -0.25]
probe_flange: [0.5, 0.1, 0.25]
reference:
  probe: tip
  component: z
  value: -9.875828785e-4
  source: "beam theory, P L^3 / (3 E I) + P L / (G t_w h)"
