# A symmetric cross-ply [0/90/0] laminate of the orthotropic ply, simply supported, uniform
# pressure; against the Navier double series (D16 = D26 = 0) (tests/sections).
mesh: {file: ../../../meshes/square.geo, size: 0.015625}
material: {E: 1, nu: 0.3, thickness: 0.01, ud: {E1: 25e3, E2: 1e3, G12: 0.5e3, nu12: 0.25}}
section:
  plate: {plies: [ud, ud, ud], ply_thickness: [0.0025, 0.005, 0.0025], ply_angle: [0, 90, 0]}
model: {linear: true}
bc: {pinned: boundary}
load: {pressure: 1e-6}
probe: center
probe_center: [0.5, 0.5, 0]
