# Cantilever strip under an end shear force (Sze, Liu & Lo 2004; docs/benchmarks.md section 3):
# L = 10, b = 1, t = 0.1, E = 1.2e6, nu = 0 (EI = 100), clamped at x = 0, a total transverse
# force P = 4 (Pmax) spread along the tip edge. Elastica at P L^2 / EI = 4: w_tip / L = 0.66996,
# -u_tip / L = 0.32894; at 1: 0.30172 and 0.05643; at 2: 0.49346 and 0.16064.
# morley: +3.4e-04 on w_tip at h = 0.25.
mesh: {file: ../meshes/cantilever_strip.geo, size: 0.25}
material: {E: 1.2e6, nu: 0.0, thickness: 0.1}
model: {bending: morley}   # free long edges: the hinge model (effective nu -1/3) is 1-2 % off
bc: {clamped: clamp}
load:
  force: tip
  force_tip: [0, 0, 4]
  steps: 8
probe: tip
probe_tip: [10, 0.5, 0]
reference: {probe: tip, component: z, value: 6.6996, source: "elastica, P L^2/EI = 4"}
