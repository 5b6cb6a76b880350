# An orthotropic (E1/E2 = 25) simply supported square under uniform pressure, fibres along x;
# against the Navier double series with D11, D22, D12 + 2 D66 (tests/sections).
mesh: {file: ../../../meshes/square.geo, size: 0.015625}
material: {E: 1, nu: 0.3, thickness: 0.01, ud: {E1: 25e3, E2: 1e3, G12: 0.5e3, nu12: 0.25}}
section:
  plate: {thickness: 0.01, material: ud, orientation: [1, 0, 0]}
model: {linear: true}
bc: {pinned: boundary}
load: {pressure: 1e-6}
probe: center
probe_center: [0.5, 0.5, 0]
