# bad input: a plate that no support holds (a mechanism: its rigid-body motions are free), linear,
# under a pressure: the factorization's solution leaves a residual larger than the load. One
# clear error that names the supports, exit 1, no cutbacks (it was 8 cutbacks and advice about
# load steps).
mesh: {file: ../../../meshes/square.geo, size: 0.1}
material: {E: 1.092e6, nu: 0.3, thickness: 0.01}
model: {linear: true}
load: {pressure: 1.0e-4}
