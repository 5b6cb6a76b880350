# bad input: -accuracy on a case without probes (nothing whose error it could estimate)
mesh: {file: ../../../meshes/square.geo, size: 0.25}
material: {E: 1.092e6, nu: 0.3, thickness: 0.01}
bc: {clamped: boundary}
load: {pressure: 1.0e-4}
