# Model advice: the small clamped square the warnings' cases change one thing of (h = 0.1,
# linear: a fraction of a second). As it is (morley, clamped, w = 1e-4 t) it is clean.
mesh: {file: ../../../meshes/square.geo, size: 0.1}
material: {E: 1.092e6, nu: 0.3, thickness: 0.01}
model: {bending: morley, linear: true}
bc: {clamped: boundary}
load: {pressure: 1.0e-4}
