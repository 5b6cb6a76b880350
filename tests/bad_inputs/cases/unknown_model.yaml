# bad input: an unknown model name
mesh: {file: ../../../meshes/square.geo, size: 0.25}
material: {E: 1.092e6, nu: 0.3, thickness: 0.01}
model: {bending: kirchhoff}
bc: {clamped: boundary}
load: {pressure: 1.0e-4}
probe: center
probe_center: 0.5,0.5,0
