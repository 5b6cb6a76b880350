# Model advice: a simply supported (pinned) unit disk, h = 0.1: its edge is curved, so its
# deflection depends on nu ((5 + nu)/(1 + nu) q a^4/(64 D)). Clean with morley.
mesh: {file: ../../../meshes/disk.geo, size: 0.1}
material: {E: 1.092e6, nu: 0.3, thickness: 0.01}
model: {bending: morley, linear: true}
bc: {pinned: boundary}
load: {pressure: 1.0e-4}
