# A free plate (a quarter: symmetry planes, u_z held at one point) under a linear temperature
# change through its thickness: it curves by alpha dTg / t without a moment (tests/sections).
mesh: {file: ../../../meshes/square.geo, size: 0.0625}
material: {E: 1e4, nu: 0.3, thickness: 0.01, alpha: 1e-5}
model: {linear: true}
bc: {symmetry_x: left, symmetry_y: bottom, fix_z: center}
load: {temperature_gradient: 1}
probe: center
probe_center: [0.5, 0.5, 0]
