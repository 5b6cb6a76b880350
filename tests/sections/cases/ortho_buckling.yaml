# Buckling of the orthotropic simply supported square in uniaxial compression along its fibres:
# N_cr = (pi / b)^2 [D11 (m b / a)^2 + 2 (D12 + 2 D66) + D22 (a / (m b))^2], m = 2 here
# (tests/sections).
mesh: {file: ../../../meshes/square.geo, size: 0.015625}
material: {E: 1, nu: 0.3, thickness: 0.01, ud: {E1: 25e3, E2: 1e3, G12: 0.5e3, nu12: 0.25}}
section:
  plate: {thickness: 0.01, material: ud}
analysis: buckling
buckling: {modes: 2}
bc: {fix_z: boundary, fix_x: left, fix_y: center}
load: {force: right, force_right: [-1, 0, 0]}
probe: center
probe_center: [0.5, 0.5, 0]
