# The I-beam with its web off the flanges' middle (y = 0.1), the tip load at the shear center
# on the top flange (meshes/i_beam_offset.geo), so that it bends without twisting: the same
# beam theory (tests/sections).
mesh: {file: ../../../meshes/i_beam_offset.geo, size: 0.05}
material: {E: 2e7, nu: 0.3, thickness: 0.02, steel: {E: 2e7, nu: 0.3}}
section:
  flange_top: {thickness: 0.03, material: steel}
  flange_bottom: {thickness: 0.03, material: steel}
  web: {thickness: 0.02, material: steel}
model: {linear: true}
bc: {clamped: root}
load: {force: load, force_load: [0, 0, -0.1]}
probe: tip,flange
probe_tip: [10, 0.1, -0.25]
probe_flange: [0.5, 0.1, 0.25]
