# bad input: a group name the mesh does not have
mesh: {file: ../../../meshes/square.geo, size: 0.25}
material: {E: 1.092e6, nu: 0.3, thickness: 0.01}
bc: {clamped: boundry}
load: {pressure: 1.0e-4}
probe: center
probe_center: 0.5,0.5,0
