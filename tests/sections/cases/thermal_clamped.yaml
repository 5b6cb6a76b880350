# A clamped plate under a temperature change, uniform (dT0 = 2) and linear through its thickness
# (dTg = 1): it stays flat and carries the membrane force -E alpha t dT0 / (1 - nu) and the
# moment -E alpha dTg t^2 / (12 (1 - nu)); each edge's reaction is that force times its length,
# and the four balance (tests/sections).
mesh: {file: ../../../meshes/square.geo, size: 0.0625}
material: {E: 1e4, nu: 0.3, thickness: 0.01, alpha: 1e-5}
model: {linear: true}
bc: {clamped: [left, right, bottom, top]}
load: {temperature: 2, temperature_gradient: 1}
probe: center
probe_center: [0.5, 0.5, 0]
