# A stiffened panel: a 1 x 1 aluminium skin, 2 mm thick, with two blade stiffeners 60 mm deep
# and 3 mm thick along x below it (meshes/stiffened_panel.geo), two sections meeting at junction
# edges; the skin and the stiffeners' ends simply supported, a uniform load of 10 kPa on the skin
# (a dead load by area: a pressure that does not follow the skin's small rotations). Units: m,
# Pa.
mesh: {file: ../meshes/stiffened_panel.geo, size: 0.025}
material:
  E: 7.0e10
  nu: 0.33
  thickness: 0.002
  aluminium: {E: 7.0e10, nu: 0.33}
section:
  skin: {thickness: 0.002, material: aluminium}
  stiffeners: {thickness: 0.003, material: aluminium}
bc: {pinned: edges, fix_z: ends}
load: {force: skin, force_skin: [0, 0, -1.0e4]}
probe: center
probe_center: [0.5, 0.5, 0]
