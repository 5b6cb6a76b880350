# bad input: an output folder that cannot be written (under /dev/null)
mesh: {file: ../../../meshes/square.geo, size: 0.25}
material: {E: 1.092e6, nu: 0.3, thickness: 0.01}
bc: {clamped: boundary}
output: /dev/null/thinshell
load: {pressure: 1.0e-4}
probe: center
probe_center: 0.5,0.5,0
