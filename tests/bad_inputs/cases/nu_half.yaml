# bad input: Poisson ratio 0.5 (outside (-1, 0.5))
mesh: {file: ../../../meshes/square.geo, size: 0.25}
material: {E: 1.092e6, nu: 0.5, thickness: 0.01}
bc: {clamped: boundary}
load: {pressure: 1.0e-4}
probe: center
probe_center: 0.5,0.5,0
