# A cantilever of two sections (tests/sections): the strip's root half 0.2 thick, its end half
# 0.1, nu = 0 (a beam), a tip load; against beam theory for the stepped beam,
# w_tip = P / (3 E) [(L^3 - (L - a)^3) / I1 + (L - a)^3 / I2].
mesh: {file: ../../../meshes/stepped_strip.geo, size: 0.125}
material: {E: 1.2e6, nu: 0, thickness: 0.1, steel: {E: 1.2e6, nu: 0}}
section:
  root: {thickness: 0.2, material: steel}
  end: {thickness: 0.1, material: steel}
model: {linear: true}
bc: {clamped: clamp}
load: {force: tip, force_tip: [0, 0, -1e-4]}
probe: tip
probe_tip: [10, 0.5, 0]
